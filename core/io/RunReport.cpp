// Report model helpers: C-locale number formatting (the model is built by widgets' ReportBuilder).
#include "mtp/io/RunReport.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

namespace mtp {

std::string formatFixed(double v, int decimals) {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::array<char, 64> buf{};
  auto res =
      std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::fixed, std::clamp(decimals, 0, 17));
  if (res.ec != std::errc()) return "n/a";
  std::string s(buf.data(), res.ptr);
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);  // no "-0.00"
  return s;
}

std::string formatExact(double v) {
  if (std::isnan(v)) return "";
  std::array<char, 64> buf{};
  auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return res.ec == std::errc() ? std::string(buf.data(), res.ptr) : std::string();
}

}  // namespace mtp
