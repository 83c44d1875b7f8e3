// `mtp report` streams the run file: its peak memory does not grow with the run's length (an
// 8-hour run at 1 kHz is 28.8 M ticks). Two runs, 30 s and 300 s of ticks, are reported to HTML
// and CSV; the peak resident set of each `mtp report` child is read from wait4().
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "CliRun.h"

extern char** environ;

namespace fs = std::filesystem;

namespace {

/// Runs `mtp ARGS…` (stdout and stderr to /dev/null); exit status and peak resident set (kB).
struct Child {
  int status = -1;
  long maxRssKb = -1;
};
Child runMeasured(const std::vector<std::string>& args) {
  std::vector<std::string> argv{MTP_CLI};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  Child c;
  const int rc = posix_spawn(&pid, MTP_CLI, &fa, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return c;
  int st = 0;
  rusage ru{};
  if (wait4(pid, &st, 0, &ru) != pid) return c;
  c.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  c.maxRssKb = ru.ru_maxrss;
  return c;
}

/// A slow arc of 300 µm radius for `seconds`, sampled every 0.1 s (a CSV path).
fs::path writeArc(const fs::path& dir, int seconds) {
  const fs::path p = dir / ("arc" + std::to_string(seconds) + ".csv");
  std::ofstream out(p);
  out << "t_s,x_um,y_um\n";
  for (int i = 0; i <= seconds * 10; ++i) {
    const double t = 0.1 * i;
    out << t << ',' << 300 * std::cos(0.05 * t) - 300 << ',' << 300 * std::sin(0.05 * t) << '\n';
  }
  return p;
}

TEST(ReportMemory, PeakMemoryDoesNotGrowWithTheRunLength) {
  const fs::path dir = fs::temp_directory_path() / ("mtp-report-memory-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  long rss[2][2] = {};  // [run][format]
  const int lengths[2] = {30, 300};
  for (int r = 0; r < 2; ++r) {
    const fs::path run = dir / ("run" + std::to_string(lengths[r]) + ".mtprun");
    const Child sim = runMeasured(
        {"simulate", "--path", writeArc(dir, lengths[r]).string(), "--vision", "model", "--out", run.string()});
    ASSERT_EQ(sim.status, 0) << "simulate " << lengths[r] << " s";
    int f = 0;
    for (const char* ext : {"html", "csv"}) {
      const Child rep =
          runMeasured({"report", run.string(), "--out", (dir / ("r." + std::string(ext))).string(), "--overwrite"});
      ASSERT_EQ(rep.status, 0) << "report " << ext;
      rss[r][f++] = rep.maxRssKb;
    }
  }
  // 270 000 more ticks: reading them all (≈ 336 B each with the derived series) would add ≈ 90 MB.
  // Streaming adds only the SQLite page cache and allocator noise.
  for (int f = 0; f < 2; ++f) {
    EXPECT_LT(rss[1][f] - rss[0][f], 16 * 1024)
        << (f ? "csv" : "html") << ": " << rss[0][f] << " kB at 30 s, " << rss[1][f] << " kB at 300 s";
    EXPECT_LT(rss[1][f], 300 * 1024) << "kB";
  }
  fs::remove_all(dir);
}

}  // namespace
