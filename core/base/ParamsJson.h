#pragma once
// JSON save/load and range validation of any params struct that has visit().
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "base/Result.h"
#include "base/Params.h"

namespace osteo {

struct JsonWriter {
  nlohmann::json& j;
  template <class T>
  void operator()(const char* name, const T& field, Range, const char*) { j[name] = field; }
};

// The range problem of one field, or "": NaN and infinities are never a parameter's value.
template <class T>
std::string rangeProblem(const char* name, const T& field, Range r) {
  if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
    const double v = double(field);
    if (!std::isfinite(v)) return std::string("parameter '") + name + "' is not a finite number";
    if (!(v >= r.lo && v <= r.hi))
      return std::string("parameter '") + name + "' = " + std::to_string(v) + " is outside [" + std::to_string(r.lo) + ", " +
             std::to_string(r.hi) + "]";
  }
  return {};
}

// True if j holds a number that is not finite anywhere inside (a 1e999 in a file reads as infinity).
inline bool holdsNonFinite(const nlohmann::json& j) {
  if (j.is_number_float()) return !std::isfinite(j.get<double>());
  if (j.is_structured())
    for (const auto& v : j)
      if (holdsNonFinite(v)) return true;
  return false;
}

// Reads the fields present in j (absent ones keep their defaults) and checks ranges; the first
// problem is kept in `error` with the field's name. `known` counts the fields of j it knew.
struct JsonReader {
  const nlohmann::json& j;
  std::string error;
  size_t known = 0;
  template <class T>
  void operator()(const char* name, T& field, Range r, const char*) {
    if (!j.contains(name)) return;
    ++known;
    if (!error.empty()) return;
    if (holdsNonFinite(j.at(name))) {
      error = std::string("parameter '") + name + "' is not a finite number";
      return;
    }
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      const auto& v = j.at(name);  // a float cast to an integer out of its range is undefined
      if (v.is_number_float() && !(v.get<double>() == std::floor(v.get<double>()) &&
                                   v.get<double>() >= double(std::numeric_limits<T>::min()) &&
                                   v.get<double>() <= double(std::numeric_limits<T>::max()))) {
        error = std::string("parameter '") + name + "' must be a whole number in range";
        return;
      }
    }
    try {
      field = j.at(name).get<T>();
    } catch (const std::exception& e) {
      error = std::string("parameter '") + name + "': " + e.what();
      return;
    }
    error = rangeProblem(name, field, r);
  }
};

struct RangeChecker {
  std::string error;
  template <class T>
  void operator()(const char* name, const T& field, Range r, const char*) {
    if (error.empty()) error = rangeProblem(name, field, r);
  }
};

template <class P>
nlohmann::json paramsToJson(const P& p) {
  nlohmann::json j = nlohmann::json::object();
  JsonWriter w{j};
  P copy = p;  // visit() is one non-const declaration for readers and writers alike
  copy.visit(w);
  return j;
}

// The first field of j that P does not declare (a typo must not be silently ignored).
template <class P>
std::string unknownField(P p, const nlohmann::json& j) {
  std::vector<std::string> names;
  auto collect = [&](const char* name, auto&, Range, const char*) { names.emplace_back(name); };
  p.visit(collect);
  for (const auto& [key, value] : j.items())
    if (std::find(names.begin(), names.end(), key) == names.end()) return key;
  return {};
}

template <class P>
Result<P> paramsFromJson(const nlohmann::json& j, P p = {}) {
  if (!j.is_object()) return badInput(std::string(P::kStage) + ": parameters must be a JSON object");
  JsonReader r{j, {}};
  p.visit(r);
  if (!r.error.empty()) return badInput(std::string(P::kStage) + ": " + r.error);
  if (r.known != j.size()) return badInput(std::string(P::kStage) + ": unknown parameter '" + unknownField(p, j) + "'");
  return p;
}

template <class P>
Status validate(const P& p) {
  RangeChecker c;
  P copy = p;
  copy.visit(c);
  if (!c.error.empty()) return badInput(std::string(P::kStage) + ": " + c.error);
  return ok();
}

}  // namespace osteo
