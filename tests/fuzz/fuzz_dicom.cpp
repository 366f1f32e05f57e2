// DICOM Part-10 bytes into the bounds-checked parser, then the accessors the reader uses.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/DicomParser.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<char> bytes(data, data + size);
  auto h = osteo::io::parseDicom(bytes, "fuzz.dcm");
  if (!h) return 0;
  for (const auto& [tag, value] : h->values) {
    (void)h->text(tag);
    (void)h->numbers(tag);
    (void)h->number(tag, 0);
    (void)h->unsignedShort(tag, 0);
  }
  (void)h->nativePixels();
  return 0;
}
