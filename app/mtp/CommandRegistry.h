#pragma once
// Subcommands of `mtp` register themselves at static-initialisation time:
//   static const bool kRegistered = mtp::cli::registerCommand({"render", "…", &setupRender});
// A setup function adds its options to the CLI11 subcommand and returns the function that runs it
// (exit status: 0 done, 1 failed, 2 usage or configuration error).

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace mtp::cli {

using Runner = std::function<int()>;

struct Command {
  std::string name;
  std::string help;
  std::function<Runner(CLI::App& sub)> setup;
};

bool registerCommand(Command command);
const std::vector<Command>& commands();

}  // namespace mtp::cli
