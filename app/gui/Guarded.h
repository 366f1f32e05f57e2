#pragma once
// A worker thread's body under the top-level guard: what a library throws (ITK, VTK, bad_alloc)
// becomes the job's error text, shown to the user, instead of ending the session.
#include <QString>

#include "base/Guard.h"

namespace osteo::app {

template <class F>
QString guarded(F&& body) {
  try {
    return body();
  } catch (...) {
    return QString::fromStdString(currentExceptionMessage());
  }
}

}  // namespace osteo::app
