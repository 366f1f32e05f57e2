#pragma once
// Whether a JSON document declares itself as one of ours ("format": "osteomesh-..."). A document
// whose "format" is not a string (a fuzzer's duplicate key, a hand edit) is simply not ours:
// nlohmann's value() would throw a type error there instead.
#include <string_view>

#include <nlohmann/json.hpp>

namespace osteo {

inline bool isFormat(const nlohmann::json& j, std::string_view format) {
  if (!j.is_object()) return false;
  const auto f = j.find("format");
  return f != j.end() && f->is_string() && f->get_ref<const std::string&>() == format;
}

}  // namespace osteo
