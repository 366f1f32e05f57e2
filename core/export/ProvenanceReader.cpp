// Reading a recipe back out of an exported file: apart from Provenance.cpp, which links the
// libraries it names, so that the recipe parser's fuzz target builds without them.
#include "export/Provenance.h"

namespace osteo::exporter {

std::optional<std::string> recipeFromProvenance(std::istream& file) {
  // The writers' comment prefixes: .inp "** ", OBJ "# ", PLY "comment ", VTU "  ", .msh none.
  static const char* kPrefixes[] = {"** ", "# ", "comment ", "  ", ""};
  std::string line, json;
  bool inRecipe = false;
  for (int read = 0; std::getline(file, line); ++read) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    bool recipeLine = false;
    for (const char* prefix : kPrefixes) {
      const std::string start = std::string(prefix) + "Recipe: ";
      if (line.rfind(start, 0) == 0) {
        json += line.substr(start.size());
        recipeLine = true;
        break;
      }
    }
    if (inRecipe && !recipeLine) break;  // the recipe's lines are consecutive
    inRecipe = recipeLine;
    if (!inRecipe && json.empty() && read > 200) break;  // the header is over: no recipe in this file
  }
  if (json.empty()) return std::nullopt;
  return json;
}

}  // namespace osteo::exporter
