#pragma once
// What every exported text file says about its making: OsteoMesh's version, the libraries', and the
// recipe (JSON) that produced it, as comment lines with the format's comment prefix.
#include <istream>
#include <optional>
#include <string>

namespace osteo::exporter {

struct Provenance {
  std::string recipeJson;  // compact JSON of the recipe, "" if none
};

std::string libraryVersions();  // "ITK 5.2.1, VTK 9.1.0, TetGen 1.5.0, GDCM 3.0.21, nlohmann-json 3.11.2"
// Comment lines, each starting with `prefix` (e.g. "** " for .inp, "# " for OBJ/PLY); the recipe
// spans several "Recipe: " lines of at most 100 characters.
std::string provenanceComment(const Provenance& p, const std::string& prefix);
// The recipe JSON of a file written with provenanceComment (any of the prefixes the writers use),
// or nothing when the file carries none. Reads only as far as the end of the recipe's lines.
std::optional<std::string> recipeFromProvenance(std::istream& file);

}  // namespace osteo::exporter
