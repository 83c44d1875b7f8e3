#pragma once
// Helpers shared by the `mtp` subcommands: setup loading, JSON output in the C locale, option
// checks with short messages, and the one rule for output files (an existing one is replaced only
// with --overwrite; an input of the same call is never written over).

#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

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

/// Option check: a finite number > 0 (`unit` in the message, e.g. "Hz"): "must be > 0 Hz, got 0".
CLI::Validator positiveNumber(const std::string& unit = "");
/// Option check: a finite number ≥ 0.
CLI::Validator nonNegativeNumber(const std::string& unit = "");
/// Option check: an integer ≥ `min`.
CLI::Validator integerAtLeast(long long min);

/// True when `path` ends in `ext` (".mtprun"), compared without regard to case.
bool hasExtension(const std::filesystem::path& path, const std::string& ext);

/// The output rule: throws UsageError naming `option` and `path` when `path` exists and
/// !`overwrite`, is a directory, a dangling symbolic link or not a regular file, or is the same
/// file as one of `inputs` ({option name, path}; empty paths are skipped) — never written over,
/// even with --overwrite.
void checkOutputFile(const std::string& option, const std::string& path, bool overwrite,
                     const std::vector<std::pair<std::string, std::string>>& inputs = {});

}  // namespace mtp::cli
