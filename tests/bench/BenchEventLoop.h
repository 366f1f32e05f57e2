#pragma once
// Waiting in a real event loop (a processEvents spin would itself take a core from the job measured).
#include <QElapsedTimer>
#include <QEventLoop>
#include <QTimer>
#include <functional>

namespace osteo::bench {

inline void waitUntil(const std::function<bool()>& done, int timeoutMs, int pollMs = 2) {
  QEventLoop loop;
  QTimer poll;
  QElapsedTimer t;
  t.start();
  QObject::connect(&poll, &QTimer::timeout, [&] {
    if (done() || t.elapsed() > timeoutMs) loop.quit();
  });
  poll.start(pollMs);
  loop.exec();
}

}  // namespace osteo::bench
