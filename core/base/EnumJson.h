#pragma once
// Strict JSON names for enums: unlike NLOHMANN_JSON_SERIALIZE_ENUM, an unknown name is an error
// (a typo in a recipe must not silently pick the first value).
#include <array>
#include <stdexcept>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

namespace osteo {

template <class E, size_t N>
void enumToJson(nlohmann::json& j, E value, const std::array<std::pair<E, const char*>, N>& names) {
  for (const auto& [v, n] : names)
    if (v == value) {
      j = n;
      return;
    }
  throw std::invalid_argument("enum value without a name");
}

template <class E, size_t N>
void enumFromJson(const nlohmann::json& j, E& value, const std::array<std::pair<E, const char*>, N>& names) {
  const std::string s = j.get<std::string>();
  std::string known;
  for (const auto& [v, n] : names) {
    if (s == n) {
      value = v;
      return;
    }
    known += std::string(known.empty() ? "" : ", ") + n;
  }
  throw std::invalid_argument("'" + s + "' is not one of " + known);
}

}  // namespace osteo
