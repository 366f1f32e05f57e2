#pragma once
// Process memory figures from /proc/self/status, in bytes.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace osteo {
int64_t peakResidentBytes();     // VmHWM: the high-water mark of resident memory
int64_t currentResidentBytes();  // VmRSS
int64_t availableBytes();        // MemAvailable of /proc/meminfo: what a new allocation may take
// "12 MB" (in bytes below a megabyte); a double: a header may claim more bytes than any integer holds.
std::string sizeText(double bytes);

// Hands the whole pages inside [begin, begin + bytes) back to the system (their contents are lost).
void releasePages(const void* begin, size_t bytes);

// `from` converted element by element, its pages handed back as they are read and the result's
// pages taken as they are written: a volume changes type without both copies resident at once.
template <class To, class From, class F>
std::vector<To> convertReleasing(std::vector<From>&& from, F convert) {
  constexpr size_t kChunk = size_t(1) << 20;
  std::vector<To> to;
  to.reserve(from.size());  // address space only: pages are taken when written
  for (size_t begin = 0; begin < from.size(); begin += kChunk) {
    const size_t end = std::min(from.size(), begin + kChunk);
    for (size_t i = begin; i < end; ++i) to.push_back(convert(from[i]));
    releasePages(from.data(), end * sizeof(From));
  }
  std::vector<From>().swap(from);
  return to;
}
}  // namespace osteo
