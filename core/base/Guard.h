#pragma once
// The top-level guards' words for an exception that escaped a library (ITK, VTK, GDCM, nlohmann,
// std::bad_alloc): one line for the user instead of a terminated program. Call inside a catch.
#include <string>

namespace osteo {

std::string currentExceptionMessage();

// The message with its line breaks made spaces: a library's message (ITK's) has several lines.
std::string oneLine(std::string message);

}  // namespace osteo
