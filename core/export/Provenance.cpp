#include "export/Provenance.h"

#include <algorithm>
#include <cctype>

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
  // Loose header parsers look for keywords anywhere in a line, comments included (TetGen's PLY
  // reader takes "...element...face..." for a face count, and "end_header" ends its header): a line
  // is cut inside any such word, so that no line holds one whole.
  constexpr size_t kChunk = 100;
  static const char* kKeywords[] = {"element", "vertex", "face", "format", "end_header", "$end"};
  const std::string& json = p.recipeJson;
  for (size_t at = 0; at < json.size();) {
    size_t len = std::min(kChunk, json.size() - at);
    std::string lower = json.substr(at, len);
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    for (const char* k : kKeywords)
      if (size_t found = lower.find(k); found != std::string::npos) len = std::min(len, found + 1);
    s += prefix + "Recipe: " + json.substr(at, len) + "\n";
    at += len;
  }
  return s;
}

}  // namespace osteo::exporter
