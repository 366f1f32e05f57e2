#pragma once
// parallelFor: splits [begin, end) over the machine's hardware threads (std::thread, no Qt).
#include <cstdint>
#include <functional>

namespace osteo {

// Number of worker threads stages use; OSTEO_THREADS overrides the hardware count.
int workerCount();

// Calls body(i) for every i in [begin, end), in contiguous chunks, one chunk per thread.
void parallelFor(int64_t begin, int64_t end, const std::function<void(int64_t)>& body);

}  // namespace osteo
