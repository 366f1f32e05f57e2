#pragma once
// The median of a sample, the upper one of an even count, found in place (the values are reordered).
#include <algorithm>
#include <vector>

namespace osteo {

template <class T>
T medianInPlace(std::vector<T>& values) {  // values: not empty
  const auto mid = values.begin() + std::ptrdiff_t(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

}  // namespace osteo
