#pragma once
// A bounds-checked reader of DICOM Part-10 files: the file meta group, then the data set in implicit
// or explicit VR little endian, with nested sequences and encapsulated pixel data walked (not decoded).
// Every length is checked against the file, so a truncated or corrupt file is an error naming the
// element, never a crash: Debian's GDCM aborts on such files, so it only decodes compressed pixels
// of files this parser has accepted.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "base/Result.h"

namespace osteo::io {

using DicomTag = uint32_t;  // (group << 16) | element
constexpr DicomTag dicomTag(uint16_t group, uint16_t element) { return (uint32_t(group) << 16) | element; }

struct DicomHeader {
  std::string transferSyntax;
  std::map<DicomTag, std::string> values;  // top-level elements: raw bytes of each value
  bool hasPixelData = false;
  bool encapsulated = false;     // compressed pixel data in fragments
  int64_t pixelOffset = 0;       // file offset of the pixel bytes (native encoding)
  int64_t pixelLength = 0;
  int64_t fileSize = 0;

  std::string text(DicomTag t) const;          // a string value without padding
  std::vector<double> numbers(DicomTag t) const;  // a DS/IS multi-value
  double number(DicomTag t, double fallback) const;
  int unsignedShort(DicomTag t, int fallback) const;  // a US value
  bool has(DicomTag t) const { return values.count(t) != 0; }
  bool nativePixels() const;  // uncompressed little-endian pixel data
};

// Parses the file at `path`. `bytes` is its content (the caller reads it, so tests can feed buffers).
Result<DicomHeader> parseDicom(const std::vector<char>& bytes, const std::string& name);
// Reads a whole file into `bytes` (reused by the caller: per-file allocations of this size go through
// mmap/munmap, whose locking stalls the other threads' page faults, the GUI's among them).
Status readFileBytes(const std::string& path, std::vector<char>& bytes);

}  // namespace osteo::io
