#pragma once
// Errors are values (Jolt's ShapeResult): a message that names the file, the line, the key
// and what was expected. The engine never aborts on bad input.
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace dem {

struct Error {
  std::string message;
};

// Either a value or an Error. Access the value only after checking ok().
template <class T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}
  Result(Error error) : v_(std::move(error)) {}
  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() { return std::get<0>(v_); }
  const T& value() const { return std::get<0>(v_); }
  T& operator*() { return value(); }
  const T& operator*() const { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

// Success or an Error, for calls that return nothing.
class Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)) {}
  static Status success() { return {}; }
  bool ok() const { return !error_.has_value(); }
  explicit operator bool() const { return ok(); }
  const Error& error() const { return *error_; }

 private:
  std::optional<Error> error_;
};

// Thrown only inside the engine's loaders and caught at the API boundary, where it becomes
// an Error value. Never escapes a public function.
struct ErrorException : std::runtime_error {
  explicit ErrorException(const std::string& m) : std::runtime_error(m) {}
};

}  // namespace dem
