// Text into the cohort manifest's CSV parser (osteomesh-cli batch): quotes, line breaks, columns.
#include <cstddef>
#include <cstdint>
#include <string>

#include "pipeline/Manifest.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto rows = osteo::pipeline::parseManifest(text, "/data");
  if (rows)
    for (const auto& r : *rows) (void)osteo::pipeline::csvField(r.id + r.scan);
  return 0;
}
