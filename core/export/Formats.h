#pragma once
// Every export format, declared once: its id (recipes, --formats), the file-name ending, whether it
// holds the volume mesh (and so needs a TetGen stage) and what the export dialog calls it. The
// recipe checker, the exporter, the dialog, the command line's usage and its man page read this table.
#include <array>
#include <string>
#include <string_view>

namespace osteo::exporter {

struct ExportFormat {
  const char* id;
  const char* ending;  // appended to the export's name
  bool volume;         // tetrahedra (else the surface)
  const char* title;
};

inline constexpr std::array<ExportFormat, 8> kExportFormats{{
    {"inp", ".inp", true, "Abaqus/CalculiX deck (.inp)"},
    {"msh", ".msh", true, "Gmsh 4.1 (.msh)"},
    {"msh22", "-v22.msh", true, "Gmsh 2.2 (.msh)"},
    {"vtu", ".vtu", true, "VTK unstructured grid (.vtu)"},
    {"stl", ".stl", false, "STL, binary"},
    {"stl_ascii", "-ascii.stl", false, "STL, ASCII"},
    {"ply", ".ply", false, "PLY"},
    {"obj", ".obj", false, "Wavefront OBJ"},
}};

inline const ExportFormat* findExportFormat(std::string_view id) {
  for (const auto& f : kExportFormats)
    if (id == f.id) return &f;
  return nullptr;
}

// "inp,msh,...": the ids joined by `separator`.
inline std::string exportFormatIds(std::string_view separator = ",") {
  std::string ids;
  for (const auto& f : kExportFormats) ids += (ids.empty() ? "" : std::string(separator)) + f.id;
  return ids;
}

}  // namespace osteo::exporter
