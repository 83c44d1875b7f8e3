#pragma once
// Result<T>: the value of a hot-path computation, or an error code with a message (DESIGN.md
// "Errors"). Exceptions are kept for I/O and configuration boundaries. Both are [[nodiscard]]: a
// Status that is not looked at is a compile error (-Werror).

#include <cassert>
#include <string>
#include <system_error>
#include <utility>
#include <variant>

namespace mtp {

/// An error: a typed code (an area's enum, mtp/base/ErrorCode.h, compared as `e.code ==
/// VisionErrc::TooSmall`) and a message for people.
struct Error {
  std::error_code code;
  std::string message;

  /// The code's stable snake_case name ("too_small"), as JSON output carries it.
  std::string name() const { return code.message(); }
  /// "name: message", for logs and events.
  std::string text() const { return name() + ": " + message; }
  bool operator==(const Error&) const = default;
};

/// Value of type T or an Error.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Result(Error error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  static Result fail(std::error_code code, std::string message) {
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
