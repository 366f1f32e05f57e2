// Text into the one checked number parser: numbers, whole numbers and comma-separated lists.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "base/Numbers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)osteo::parseNumber(text, "fuzz", -1e9, 1e9);
  (void)osteo::parseInteger(text, "fuzz", -1000, 1000);
  (void)osteo::parseNumberList(text, 0, "fuzz");
  return 0;
}
