#pragma once
// Typed error codes (DESIGN.md "Errors"): one enum class per area (VisionErrc, IoErrc, …) whose
// values become std::error_code through one std::error_category per area. The category's message()
// is the value's stable snake_case name ("too_small"), the machine-readable code JSON output
// carries; the human message travels beside it in Error. Values start at 1 (0 means success).

#include <concepts>
#include <cstddef>
#include <iterator>
#include <ostream>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>

namespace mtp {

/// One value of an area's error enum and its stable snake_case name.
template <typename E>
struct ErrcName {
  E code;
  std::string_view name;
};

/// Specialised by each area's error enum: `kArea` (the category's name) and `kNames` (every value
/// with its name, once).
template <typename E>
struct ErrcTable;

/// An area's error enum: an enum class with an ErrcTable.
template <typename E>
concept ErrcEnum = std::is_enum_v<E> && requires {
  { ErrcTable<E>::kArea } -> std::convertible_to<const char*>;
  ErrcTable<E>::kNames;
};

/// The snake_case name of `e` ("" for a value the table does not list).
template <ErrcEnum E>
constexpr std::string_view errcName(E e) noexcept {
  for (const auto& n : ErrcTable<E>::kNames)
    if (n.code == e) return n.name;
  return {};
}

/// True when `ErrcTable<E>::kNames` lists the values 1 … N once each, with distinct, non-empty
/// snake_case names (checked by a static_assert in each area's header).
template <ErrcEnum E>
constexpr bool errcTableIsValid() {
  const auto& t = ErrcTable<E>::kNames;
  const std::size_t n = std::size(t);
  for (std::size_t i = 0; i < n; ++i) {
    const auto v = static_cast<std::size_t>(t[i].code);
    if (v < 1 || v > n || t[i].name.empty()) return false;
    for (char c : t[i].name)
      if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
    for (std::size_t j = 0; j < i; ++j)
      if (t[j].code == t[i].code || t[j].name == t[i].name) return false;
  }
  return true;
}

/// The std::error_category of an area's error enum; message(v) is the value's snake_case name.
template <ErrcEnum E>
class ErrcCategory final : public std::error_category {
 public:
  const char* name() const noexcept override { return ErrcTable<E>::kArea; }
  std::string message(int value) const override {
    const std::string_view n = errcName(static_cast<E>(value));
    return n.empty() ? "unknown_" + std::to_string(value) : std::string(n);
  }
};

/// The one category object of `E`.
template <ErrcEnum E>
const std::error_category& errcCategory() noexcept {
  static const ErrcCategory<E> category;
  return category;
}

/// Found by ADL: makes `std::error_code ec = VisionErrc::TooSmall;` work.
template <ErrcEnum E>
std::error_code make_error_code(E e) noexcept {
  return {static_cast<int>(e), errcCategory<E>()};
}

/// Prints the snake_case name (test failure messages, logs).
template <ErrcEnum E>
std::ostream& operator<<(std::ostream& os, E e) {
  return os << errcName(e);
}

}  // namespace mtp

/// Every area's error enum converts to std::error_code.
template <mtp::ErrcEnum E>
struct std::is_error_code_enum<E> : std::true_type {};
