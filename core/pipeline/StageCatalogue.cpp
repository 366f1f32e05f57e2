#include "pipeline/StageCatalogue.h"

#include <cmath>
#include <sstream>
#include <utility>

#include "base/JsonText.h"
#include "pipeline/Recipe.h"

namespace osteo::pipeline {
namespace {

struct Describer {
  std::vector<ParamInfo>& out;
  template <class T>
  void operator()(const char* name, const T& field, Range r, const char* help) {
    out.push_back({name, nlohmann::json(field), r, help});
  }
};

template <class P>
StageInfo describe() {
  StageInfo s{P::kStage, P::kVersion, {}};
  P defaults;
  Describer d{s.params};
  defaults.visit(d);
  return s;
}

template <size_t... I>
std::vector<StageInfo> describeAll(std::index_sequence<I...>) {
  return {describe<std::variant_alternative_t<I, Stage>>()...};
}

std::string bound(double v) {
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

const std::vector<StageInfo>& stageCatalogue() {
  static const std::vector<StageInfo> all = describeAll(std::make_index_sequence<std::variant_size_v<Stage>>{});
  return all;
}

std::string catalogueText() {
  std::string out;
  for (const auto& s : stageCatalogue()) {
    out += s.id + " (v" + std::to_string(s.version) + ")\n";
    for (const auto& p : s.params) {
      out += "  " + s.id + "." + p.name + " = " + jsonText(p.value);
      if (!std::isinf(p.range.lo) || !std::isinf(p.range.hi)) out += "  [" + bound(p.range.lo) + ", " + bound(p.range.hi) + "]";
      out += "  " + p.help + "\n";
    }
  }
  return out;
}

}  // namespace osteo::pipeline
