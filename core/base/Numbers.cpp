#include "base/Numbers.h"

#include <charconv>
#include <cmath>

namespace osteo {

Result<double> parseNumber(std::string_view text, const std::string& what, double lo, double hi) {
  double v = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v, std::chars_format::general);
  if (text.empty() || ec != std::errc() || ptr != end)
    return badInput(what + ": '" + std::string(text) + "' is not a number");
  if (!std::isfinite(v)) return badInput(what + ": '" + std::string(text) + "' is not a finite number");
  if (v < lo || v > hi)
    return badInput(what + ": " + std::string(text) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

Result<int64_t> parseInteger(std::string_view text, const std::string& what, int64_t lo, int64_t hi) {
  int64_t v = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec == std::errc::invalid_argument || ptr != end)
    return badInput(what + ": '" + std::string(text) + "' is not a whole number");
  if (ec == std::errc::result_out_of_range || v < lo || v > hi)
    return badInput(what + ": " + std::string(text) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
  return v;
}

Result<std::vector<double>> parseNumberList(std::string_view text, size_t count, const std::string& what) {
  std::vector<double> out;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    auto v = parseNumber(text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start), what);
    if (!v) return v.error();
    out.push_back(*v);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (count && out.size() != count)
    return badInput(what + " needs " + std::to_string(count) + " comma-separated numbers, got '" + std::string(text) + "'");
  return out;
}

}  // namespace osteo
