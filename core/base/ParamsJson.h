#pragma once
// JSON save/load and range validation of any params struct that has visit().
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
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

// Whether v can be read as a U without an out-of-range cast (undefined for a float): a whole number
// inside U's range. Anything not a number passes: get<U>() refuses it with a type error.
template <class U>
bool wholeIn(const nlohmann::json& v) {
  constexpr double below = std::is_signed_v<U> ? double(std::numeric_limits<U>::min()) : 0.0;
  constexpr double beyond = std::is_signed_v<U> ? -double(std::numeric_limits<U>::min())  // 2^(bits-1), exact
                                                : 2.0 * (double(std::numeric_limits<U>::max() / 2) + 1.0);
  if (v.is_number_float()) {
    const double d = v.get<double>();
    return d == std::floor(d) && d >= below && d < beyond;
  }
  if (v.is_number_unsigned()) return double(v.get<uint64_t>()) < beyond;
  if (v.is_number_integer()) return double(v.get<int64_t>()) >= below && double(v.get<int64_t>()) < beyond;
  return true;
}

// Lists of whole numbers (a box, grid divisions, label values): each element is checked as a scalar is.
template <class T>
struct WholeElements : std::false_type {};
template <class U, size_t N>
struct WholeElements<std::array<U, N>> : std::bool_constant<std::is_integral_v<U> && !std::is_same_v<U, bool>> {};
template <class U>
struct WholeElements<std::vector<U>> : std::bool_constant<std::is_integral_v<U> && !std::is_same_v<U, bool>> {};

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
      if (!wholeIn<T>(j.at(name))) {  // a float cast to an integer out of its range is undefined
        error = std::string("parameter '") + name + "' must be a whole number in range";
        return;
      }
    }
    if constexpr (WholeElements<T>::value) {
      const auto& v = j.at(name);
      if (v.is_array())
        for (const auto& x : v)
          if (!wholeIn<typename T::value_type>(x)) {
            error = std::string("parameter '") + name + "' must hold whole numbers in range";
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
