// Volume file headers into the checks made before ITK sees them: the first byte picks the format
// (NIfTI, NIfTI gzip-wrapped, MetaImage, NRRD), the rest is the file.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "io/HeaderCheck.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* kEndings[] = {".nii", ".nii.gz", ".mha", ".nrrd"};
  const int format = data[0] % 4;
  const std::string path = "/tmp/osteomesh-fuzz-" + std::to_string(getpid()) + kEndings[format];
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
  if (format < 2) (void)osteo::io::checkNiftiHeader(path);
  else (void)osteo::io::checkTextHeader(path);
  (void)osteo::io::checkDataSize(path, int64_t(size) * 1000, 2);
  unlink(path.c_str());
  return 0;
}
