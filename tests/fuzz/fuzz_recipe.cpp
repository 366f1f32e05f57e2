// Recipe and preset JSON (as `run`, `segment --recipe` and the preset loader read it): every stage's
// parameters through visit(), typed and range-checked; and the recipe read back out of an exported
// file's provenance comments (`run DECK.inp`).
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "export/Provenance.h"
#include "pipeline/Recipe.h"

namespace {
void parseRecipe(const std::string& text) {
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) return;
  auto r = osteo::pipeline::recipeFromJson(j);
  if (r) (void)osteo::pipeline::recipeToJson(*r);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  parseRecipe(text);
  std::istringstream file(text);
  if (auto found = osteo::exporter::recipeFromProvenance(file)) parseRecipe(*found);
  return 0;
}
