#pragma once
// Result<T>: a value or an Error. Core functions never throw across their API; they return this.
#include <string>
#include <utility>
#include <variant>

namespace osteo {

enum class ErrorKind { BadInput, Io, Cancelled, Internal };

struct Error {
  ErrorKind kind = ErrorKind::Internal;
  std::string message;  // one line a user can act on
};

inline Error badInput(std::string m) { return {ErrorKind::BadInput, std::move(m)}; }
inline Error ioError(std::string m) { return {ErrorKind::Io, std::move(m)}; }
inline Error cancelledError() { return {ErrorKind::Cancelled, "cancelled"}; }

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}
  Result(Error e) : v_(std::move(e)) {}
  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  const T& value() const& { return std::get<0>(v_); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

struct Ok {};
using Status = Result<Ok>;
inline Status ok() { return Ok{}; }

}  // namespace osteo
