#pragma once
// JSON save/load and range validation of any params struct that has visit().
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>

#include "base/Result.h"
#include "pipeline/Params.h"

namespace osteo::pipeline {

struct JsonWriter {
  nlohmann::json& j;
  template <class T>
  void operator()(const char* name, const T& field, Range, const char*) { j[name] = field; }
};

// Reads the fields present in j (absent ones keep their defaults) and checks ranges; the first
// problem is kept in `error` with the field's name.
struct JsonReader {
  const nlohmann::json& j;
  std::string error;
  template <class T>
  void operator()(const char* name, T& field, Range r, const char*) {
    if (!error.empty() || !j.contains(name)) return;
    try {
      field = j.at(name).get<T>();
    } catch (const std::exception& e) {
      error = std::string("parameter '") + name + "': " + e.what();
      return;
    }
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      if (double(field) < r.lo || double(field) > r.hi)
        error = std::string("parameter '") + name + "' = " + std::to_string(double(field)) + " is outside [" +
                std::to_string(r.lo) + ", " + std::to_string(r.hi) + "]";
    }
  }
};

struct RangeChecker {
  std::string error;
  template <class T>
  void operator()(const char* name, const T& field, Range r, const char*) {
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      if (error.empty() && (double(field) < r.lo || double(field) > r.hi))
        error = std::string("parameter '") + name + "' = " + std::to_string(double(field)) + " is outside [" +
                std::to_string(r.lo) + ", " + std::to_string(r.hi) + "]";
    }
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

template <class P>
Result<P> paramsFromJson(const nlohmann::json& j, P p = {}) {
  if (!j.is_object()) return badInput(std::string(P::kStage) + ": parameters must be a JSON object");
  JsonReader r{j, {}};
  p.visit(r);
  if (!r.error.empty()) return badInput(std::string(P::kStage) + ": " + r.error);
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

}  // namespace osteo::pipeline
