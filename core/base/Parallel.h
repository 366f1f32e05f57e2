#pragma once
// parallelFor: splits [begin, end) over the machine's hardware threads (std::thread, no Qt).
#include <cstdint>
#include <functional>

namespace osteo {

// Number of worker threads stages use; OSTEO_THREADS overrides the hardware count.
int workerCount();

// Niceness of the threads parallelFor starts (0 = the caller's). The workstation raises it so that
// on a machine with few cores its GUI thread still gets the CPU while a job runs.
void setWorkerNiceness(int nice);

// Calls body(i) for every i in [begin, end), in contiguous chunks, one chunk per thread.
void parallelFor(int64_t begin, int64_t end, const std::function<void(int64_t)>& body);

}  // namespace osteo
