#pragma once
// Runs the built `mtp` (MTP_CLI) as a child process for the CLI integration tests.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace cli_test {

/// Exit status (−1 when it did not exit normally), captured output and its last line as JSON.
struct Output {
  int status = -1;
  std::string out;
  nlohmann::json last;  ///< last non-empty output line parsed as JSON (discarded value when not JSON)
};

/// `mtp ARGS REDIRECT`: by default stderr is merged into `out`; "2>/dev/null" keeps stdout only.
inline Output runMtp(const std::string& args, const std::string& redirect = "2>&1") {
  Output o;
  const std::string cmd = std::string(MTP_CLI) + " " + args + " " + redirect;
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

}  // namespace cli_test
