#pragma once
// Result<T>: the value of a hot-path computation, or an error code with a message (DESIGN.md
// "Errors"). Exceptions are kept for I/O and configuration boundaries.

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace mtp {

/// An error: a stable machine-readable code (snake_case, used in JSON output) and a message for people.
struct Error {
  std::string code;
  std::string message;
  bool operator==(const Error&) const = default;
};

/// Value of type T or an Error.
template <typename T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Result(Error error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  static Result fail(std::string code, std::string message) {
    return Result(Error{std::move(code), std::move(message)});
  }

  bool ok() const { return std::holds_alternative<T>(v_); }
  explicit operator bool() const { return ok(); }

  const T& value() const& {
    assert(ok());
    return std::get<T>(v_);
  }
  T& value() & {
    assert(ok());
    return std::get<T>(v_);
  }
  T&& value() && {
    assert(ok());
    return std::get<T>(std::move(v_));
  }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

  const Error& error() const {
    assert(!ok());
    return std::get<Error>(v_);
  }

 private:
  std::variant<T, Error> v_;
};

/// Result of an operation without a value.
struct Ok {
  bool operator==(const Ok&) const = default;
};
using Status = Result<Ok>;

}  // namespace mtp
