#pragma once
// The root of x's set in a union-find forest (parent[x] == x at a root), halving the path on the way.
#include <cstdint>
#include <vector>

namespace osteo {

inline int32_t findRoot(std::vector<int32_t>& parent, int32_t x) {
  while (parent[size_t(x)] != x) x = parent[size_t(x)] = parent[size_t(parent[size_t(x)])];
  return x;
}

}  // namespace osteo
