#include "base/Parallel.h"

#include <algorithm>
#include <cstdlib>
#include <atomic>
#include <sys/resource.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace osteo {

namespace {
std::atomic<int> workerNice{0};
}

void setWorkerNiceness(int nice) { workerNice = nice; }

int workerCount() {
  if (const char* env = std::getenv("OSTEO_THREADS")) {
    int n = std::atoi(env);
    if (n > 0) return n;
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

void parallelFor(int64_t begin, int64_t end, const std::function<void(int64_t)>& body) {
  const int64_t n = end - begin;
  if (n <= 0) return;
  const int64_t threads = std::min<int64_t>(workerCount(), n);
  if (threads == 1) {
    for (int64_t i = begin; i < end; ++i) body(i);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (int64_t t = 0; t < threads; ++t) {
    const int64_t b = begin + n * t / threads, e = begin + n * (t + 1) / threads;
    pool.emplace_back([b, e, &body] {
      if (const int nice = workerNice.load()) setpriority(PRIO_PROCESS, pid_t(gettid()), nice);
      for (int64_t i = b; i < e; ++i) body(i);
    });
  }
  for (auto& th : pool) th.join();
}

}  // namespace osteo
