#include "export/Provenance.h"

#include <gdcmVersion.h>
#include <itkVersion.h>
#include <nlohmann/json.hpp>
#include <vtkVersion.h>

namespace osteo::exporter {

std::string libraryVersions() {
  return std::string("ITK ") + itk::Version::GetITKVersion() + ", VTK " + vtkVersion::GetVTKVersion() +
         ", TetGen 1.5.0, GDCM " + gdcm::Version::GetVersion() + ", nlohmann-json " +
         std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." + std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
         std::to_string(NLOHMANN_JSON_VERSION_PATCH);
}

std::string provenanceComment(const Provenance& p, const std::string& prefix) {
  std::string s = prefix + "Written by OsteoMesh " + OSTEO_VERSION + "\n";
  s += prefix + "Libraries: " + libraryVersions() + "\n";
  // Solvers limit line lengths (CalculiX rejects long lines even in comments): the recipe is split
  // over lines of at most kChunk characters; concatenating the "Recipe:" lines gives the JSON back.
  constexpr size_t kChunk = 100;
  for (size_t at = 0; at < p.recipeJson.size(); at += kChunk)
    s += prefix + "Recipe: " + p.recipeJson.substr(at, kChunk) + "\n";
  return s;
}

}  // namespace osteo::exporter
