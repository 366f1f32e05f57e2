#pragma once
// Process memory figures from /proc/self/status, in bytes.
#include <cstdint>
#include <string>

namespace osteo {
int64_t peakResidentBytes();     // VmHWM: the high-water mark of resident memory
int64_t currentResidentBytes();  // VmRSS
int64_t availableBytes();        // MemAvailable of /proc/meminfo: what a new allocation may take
// "12 MB" (in bytes below a megabyte); a double: a header may claim more bytes than any integer holds.
std::string sizeText(double bytes);
}  // namespace osteo
