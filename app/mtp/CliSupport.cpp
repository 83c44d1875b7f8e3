#include "CliSupport.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iostream>

#include "mtp/io/IoErrc.h"
#include "mtp/io/OutputPath.h"

namespace mtp::cli {

Setup setupOrDefault(const std::string& path) { return path.empty() ? defaultSetup() : loadSetup(path); }

const CLI::Validator& seedValidator() {
  static const CLI::Validator kSeed(
      [](std::string& v) {
        const bool digits = !v.empty() && v.size() <= 20 && v.find_first_not_of("0123456789") == std::string::npos;
        if (digits && (v.size() < 20 || v <= "18446744073709551615")) return std::string();
        return "a seed is a whole number in [0, 18446744073709551615], got '" + v + "'";
      },
      "SEED");
  return kSeed;
}

void printJsonLine(const nlohmann::json& j) {
  std::cout << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << '\n' << std::flush;
}

namespace {

/// The value as a finite double, or an error message.
std::string parseNumber(const std::string& text, double& v) {
  std::size_t used = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return "must be a number, got '" + text + "'";
  }
  if (used != text.size()) return "must be a number, got '" + text + "'";
  if (!std::isfinite(v)) return "must be a finite number, got '" + text + "'";
  return "";
}

std::string withUnit(const std::string& unit) { return unit.empty() ? "" : " " + unit; }

}  // namespace

CLI::Validator positiveNumber(const std::string& unit) {
  return CLI::Validator(
      [unit](std::string& text) -> std::string {
        double v = 0;
        if (std::string e = parseNumber(text, v); !e.empty()) return e;
        return v > 0 ? "" : "must be > 0" + withUnit(unit) + ", got " + text;
      },
      "> 0" + withUnit(unit));
}

CLI::Validator nonNegativeNumber(const std::string& unit) {
  return CLI::Validator(
      [unit](std::string& text) -> std::string {
        double v = 0;
        if (std::string e = parseNumber(text, v); !e.empty()) return e;
        return v >= 0 ? "" : "must be ≥ 0" + withUnit(unit) + ", got " + text;
      },
      "≥ 0" + withUnit(unit));
}

CLI::Validator integerAtLeast(long long min) {
  return CLI::Validator(
      [min](std::string& text) -> std::string {
        std::size_t used = 0;
        long long v = 0;
        try {
          v = std::stoll(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != text.size()) return "must be an integer, got '" + text + "'";
        return v >= min ? "" : "must be ≥ " + std::to_string(min) + ", got " + text;
      },
      "≥ " + std::to_string(min));
}

bool hasExtension(const std::filesystem::path& path, const std::string& ext) {
  std::string e = path.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ext;
}

void checkOutputFile(const std::string& option, const std::string& path, bool overwrite,
                     const std::vector<std::pair<std::string, std::string>>& inputs) {
  for (const auto& [name, input] : inputs) {
    if (!input.empty() && sameFile(path, input))
      throw UsageError(option + " '" + path + "' is the " + name + " file of this call (not written over)");
  }
  if (Status st = checkOutputPath(path, overwrite); !st.ok()) {
    if (st.error().code == IoErrc::OutputExists)
      throw UsageError(option + " '" + path + "' exists (add --overwrite to replace it)");
    throw UsageError(option + " " + st.error().message);
  }
}

}  // namespace mtp::cli
