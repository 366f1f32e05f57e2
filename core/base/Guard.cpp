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
    return "unexpected failure: " + oneLine(e.what());
  } catch (...) {
    return "unexpected failure of unknown kind";
  }
}

std::string oneLine(std::string message) {
  for (char& c : message)
    if (c == '\n' || c == '\r') c = ' ';
  return message;
}

}  // namespace osteo
