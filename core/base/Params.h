#pragma once
// Parameter declarations shared by every stage. A params struct declares each field once in
// `template <class V> void visit(V& v)`, calling v(name, field, Range, help); the same call drives
// JSON save/load, range checks, CLI flags, the GUI's generated forms and the provenance record.
#include <limits>

namespace osteo {

struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
};

inline constexpr Range kAny{};

}  // namespace osteo
