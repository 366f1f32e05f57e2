#include "base/Guard.h"

#include <exception>
#include <new>

namespace osteo {

std::string currentExceptionMessage() {
  try {
    throw;
  } catch (const std::bad_alloc&) {
    return "out of memory: the data needs more memory than this machine has free";
  } catch (const std::exception& e) {
    std::string s = e.what();
    for (char& c : s)
      if (c == '\n' || c == '\r') c = ' ';
    return "unexpected failure: " + s;
  } catch (...) {
    return "unexpected failure of unknown kind";
  }
}

}  // namespace osteo
