#pragma once
// The one checked parser for numbers a user types or a text file holds: the whole text is the
// number (no blanks, no trailing letters, no hex), finite, inside [lo, hi]; integers are whole. The
// message names `what` (an option, a field) and quotes the text.
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "base/Result.h"

namespace osteo {

Result<double> parseNumber(std::string_view text, const std::string& what,
                           double lo = -std::numeric_limits<double>::max(), double hi = std::numeric_limits<double>::max());
Result<int64_t> parseInteger(std::string_view text, const std::string& what, int64_t lo, int64_t hi);
// "1,2,3": exactly `count` numbers separated by commas (count 0: any number of them).
Result<std::vector<double>> parseNumberList(std::string_view text, size_t count, const std::string& what);

}  // namespace osteo
