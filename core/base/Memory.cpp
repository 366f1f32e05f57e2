#include "base/Memory.h"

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
std::string sizeText(double bytes) {
  char b[64];
  if (bytes < 1024.0 * 1024.0)
    std::snprintf(b, sizeof b, "%.0f bytes", bytes);
  else
    std::snprintf(b, sizeof b, "%.0f MB", bytes / (1024.0 * 1024.0));
  return b;
}

}  // namespace osteo
