#pragma once
// Helpers shared by the `mtp` subcommands: setup loading, JSON output in the C locale.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "mtp/io/Setup.h"

namespace mtp::cli {

/// Thrown by a command for a usage error (exit status 2, message on stderr).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The setup from `path`, or the default setup when `path` is empty. Throws ConfigError.
Setup setupOrDefault(const std::string& path);
/// CLI11 check of a --seed option: a whole number in [0, 2^64 − 1] (CLI11 would wrap "-1").
const CLI::Validator& seedValidator();
/// Prints one JSON object on one line to stdout and flushes (JSON Lines).
void printJsonLine(const nlohmann::json& j);

}  // namespace mtp::cli
