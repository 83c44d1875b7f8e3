#include "CliSupport.h"

#include <iostream>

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

}  // namespace mtp::cli
