#include "CliSupport.h"

#include <iostream>

namespace mtp::cli {

Setup setupOrDefault(const std::string& path) { return path.empty() ? defaultSetup() : loadSetup(path); }

void printJsonLine(const nlohmann::json& j) {
  std::cout << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << '\n' << std::flush;
}

}  // namespace mtp::cli
