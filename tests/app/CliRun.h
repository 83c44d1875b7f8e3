#pragma once
// Runs the built `mtp` (MTP_CLI) or another shell command as a child process for the CLI
// integration tests. Each call is independent: ctest runs these tests in parallel processes, so any
// temporary file is unique per process and per call.

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace cli_test {

/// Exit status (−1 when it did not exit normally), captured output and its last line as JSON.
struct Output {
  int status = -1;
  std::string out;
  std::string err;      ///< stderr, only filled by runMtpSplit
  nlohmann::json last;  ///< last non-empty output line parsed as JSON (discarded value when not JSON)
};

/// `/bin/sh -c CMD`; stdout (and whatever CMD redirects into it) into `out`.
inline Output runShell(const std::string& cmd) {
  Output o;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return o;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) o.out.append(buf.data(), n);
  const int st = pclose(p);
  o.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::istringstream in(o.out);
  std::string line, lastLine;
  while (std::getline(in, line))
    if (!line.empty()) lastLine = line;
  if (!lastLine.empty()) o.last = nlohmann::json::parse(lastLine, nullptr, false);
  return o;
}

/// `mtp ARGS REDIRECT`: by default stderr is merged into `out`; "2>/dev/null" keeps stdout only.
/// A fresh, empty folder in the temporary directory: PREFIX-PID-N-NAME.
inline std::filesystem::path freshTempDir(const std::string& prefix, const std::string& name) {
  static std::atomic<int> calls{0};
  const auto d = std::filesystem::temp_directory_path() /
                 (prefix + "-" + std::to_string(::getpid()) + "-" + std::to_string(++calls) + "-" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// True when this process may make a private network namespace with its loopback up (root).
inline bool canUnshareNetwork() {
  static const bool ok = runShell("unshare -n sh -c 'ip link set lo up' 2>/dev/null && echo yes").out == "yes\n";
  return ok;
}

inline Output runMtp(const std::string& args, const std::string& redirect = "2>&1") {
  return runShell(std::string(MTP_CLI) + " " + args + " " + redirect);
}

/// `mtp ARGS` with stdout in `out` and stderr in `err`, kept apart.
inline Output runMtpSplit(const std::string& args) {
  static std::atomic<int> calls{0};
  const std::filesystem::path errFile =
      std::filesystem::temp_directory_path() /
      ("mtp-cli-test-" + std::to_string(::getpid()) + "-" + std::to_string(++calls) + ".err");
  Output o = runMtp(args, "2>'" + errFile.string() + "'");
  std::ifstream ef(errFile);
  std::stringstream es;
  es << ef.rdbuf();
  o.err = es.str();
  std::error_code ec;
  std::filesystem::remove(errFile, ec);
  return o;
}

/// A child `mtp ARGS` started in the background (stdout and stderr to files), for signal tests.
struct Background {
  pid_t pid = -1;
  std::filesystem::path outFile, errFile;
  /// Waits for the exit; `out`/`err` hold what it wrote. `signaled` when a signal ended it.
  Output wait(bool* signaled = nullptr) {
    Output o;
    int st = 0;
    if (waitpid(pid, &st, 0) != pid) return o;
    o.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    if (signaled) *signaled = WIFSIGNALED(st);
    auto slurp = [](const std::filesystem::path& f) {
      std::ifstream in(f);
      std::stringstream ss;
      ss << in.rdbuf();
      return ss.str();
    };
    o.out = slurp(outFile);
    o.err = slurp(errFile);
    std::istringstream in(o.out);
    std::string line, lastLine;
    while (std::getline(in, line))
      if (!line.empty()) lastLine = line;
    if (!lastLine.empty()) o.last = nlohmann::json::parse(lastLine, nullptr, false);
    std::error_code ec;
    std::filesystem::remove(outFile, ec);
    std::filesystem::remove(errFile, ec);
    return o;
  }
};

/// Starts `mtp ARGS` (through `sh -c exec`, so the pid is mtp's own).
inline Background startMtp(const std::string& args) {
  static std::atomic<int> calls{0};
  Background b;
  const std::string stem = (std::filesystem::temp_directory_path() /
                            ("mtp-cli-bg-" + std::to_string(::getpid()) + "-" + std::to_string(++calls)))
                               .string();
  b.outFile = stem + ".out";
  b.errFile = stem + ".err";
  const std::string cmd =
      "exec " + std::string(MTP_CLI) + " " + args + " >'" + b.outFile.string() + "' 2>'" + b.errFile.string() + "'";
  const char* argv[] = {"sh", "-c", cmd.c_str(), nullptr};
  if (posix_spawn(&b.pid, "/bin/sh", nullptr, nullptr, const_cast<char* const*>(argv), environ) != 0) b.pid = -1;
  return b;
}

}  // namespace cli_test
