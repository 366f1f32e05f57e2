#include "base/Memory.h"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace osteo {
namespace {
int64_t statusField(const char* key, const char* file = "/proc/self/status") {
  std::ifstream in(file);
  std::string line;
  const std::string prefix = std::string(key) + ":";
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) return std::stoll(line.substr(prefix.size())) * 1024;
  return 0;
}
}  // namespace

int64_t peakResidentBytes() { return statusField("VmHWM"); }
int64_t currentResidentBytes() { return statusField("VmRSS"); }
int64_t availableBytes() { return statusField("MemAvailable", "/proc/meminfo"); }
void releasePages(const void* begin, size_t bytes) {
  static const uintptr_t page = uintptr_t(sysconf(_SC_PAGESIZE));
  // Inward to whole pages: the allocator's bookkeeping before and after the buffer stays untouched.
  const uintptr_t lo = (uintptr_t(begin) + page - 1) / page * page, hi = (uintptr_t(begin) + bytes) / page * page;
  if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_DONTNEED);
}

std::string sizeText(double bytes) {
  char b[64];
  if (bytes < 1024.0 * 1024.0)
    std::snprintf(b, sizeof b, "%.0f bytes", bytes);
  else
    std::snprintf(b, sizeof b, "%.0f MB", bytes / (1024.0 * 1024.0));
  return b;
}

}  // namespace osteo
