#pragma once
// A whole number read from untrusted JSON (a journal, a project, a preset). nlohmann's get<int>()
// of a float, or of an integer literal too large for int64 (which it parses as a float), is a
// cast with undefined behaviour when out of range: this refuses both with an exception the
// readers already turn into an error.
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace osteo {

template <class T>
T jsonInteger(const nlohmann::json& j) {
  if (!j.is_number_integer()) throw std::invalid_argument("expected a whole number, got " + j.dump());
  if (j.is_number_unsigned()) {
    const auto v = j.get<uint64_t>();
    if (v > uint64_t(std::numeric_limits<T>::max())) throw std::out_of_range("whole number out of range: " + j.dump());
    return T(v);
  }
  const auto v = j.get<int64_t>();
  if (v < int64_t(std::numeric_limits<T>::min()) || (v > 0 && uint64_t(v) > uint64_t(std::numeric_limits<T>::max())))
    throw std::out_of_range("whole number out of range: " + j.dump());
  return T(v);
}

}  // namespace osteo
