#pragma once
// Parameter declarations shared by every stage. A params struct declares each field once in
// `template <class V> void visit(V& v)`, calling v(name, field, Range, help); the same call drives
// JSON save/load, range checks, CLI flags, the GUI's generated forms and the provenance record.
#include <array>
#include <cstddef>
#include <limits>
#include <string_view>
#include <utility>

namespace osteo {

struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
};

inline constexpr Range kAny{};

// A visitor that passes a stage's fields on under other names, for a params struct composed of
// stages' structs that keeps its own flat field names ("smooth_iterations" for the smoothing stage's
// "iterations"). Fields not listed pass under their own names.
struct FieldName {
  std::string_view from;
  const char* to;
};
template <class V, size_t N>
struct Renamed {
  V& v;
  const std::array<FieldName, N>& names;
  template <class T, class... Rest>
  void operator()(const char* name, T&& field, Rest&&... rest) {
    for (const FieldName& n : names)
      if (n.from == name) return v(n.to, std::forward<T>(field), std::forward<Rest>(rest)...);
    v(name, std::forward<T>(field), std::forward<Rest>(rest)...);
  }
};
template <class P, class V, size_t N>
void visitRenamed(P& params, V& v, const std::array<FieldName, N>& names) {
  Renamed<V, N> renamed{v, names};
  params.visit(renamed);
}

}  // namespace osteo
