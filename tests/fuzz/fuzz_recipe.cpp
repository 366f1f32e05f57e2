// Recipe and preset JSON (as `run`, `segment --recipe` and the preset loader read it): every stage's
// parameters through visit(), typed and range-checked.
#include <cstddef>
#include <cstdint>
#include <string>

#include "pipeline/Recipe.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto j = nlohmann::json::parse(std::string(reinterpret_cast<const char*>(data), size), nullptr, false);
  if (j.is_discarded()) return 0;
  auto r = osteo::pipeline::recipeFromJson(j);
  if (r) (void)osteo::pipeline::recipeToJson(*r);
  return 0;
}
