// Output files: the one rule (no existing file without overwrite, no directory, no dangling link),
// written whole or not at all, the reason of a failed write in the message.
#include "mtp/io/AtomicOutputFile.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <string>

#include "mtp/io/IoErrc.h"
#include "mtp/io/OutputPath.h"

namespace fs = std::filesystem;
using namespace mtp;

namespace {

fs::path tempDir() {
  const fs::path d = fs::temp_directory_path() / ("mtp-atomic-out-" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

TEST(OutputPath, RefusesWhatIsNotANewOrReplaceableFile) {
  const fs::path d = tempDir();
  EXPECT_TRUE(checkOutputPath(d / "new.csv", false).ok());
  std::ofstream(d / "old.csv") << "x";
  EXPECT_EQ(checkOutputPath(d / "old.csv", false).error().code, IoErrc::OutputExists);
  EXPECT_TRUE(checkOutputPath(d / "old.csv", true).ok());
  fs::create_directories(d / "dir.csv");
  EXPECT_EQ(checkOutputPath(d / "dir.csv", true).error().code, IoErrc::OutputRefused);
  fs::remove(d / "dangling.csv");
  fs::create_symlink(d / "missing-target.csv", d / "dangling.csv");
  const Status dangling = checkOutputPath(d / "dangling.csv", true);
  ASSERT_FALSE(dangling.ok());
  EXPECT_NE(dangling.error().message.find("dangling.csv"), std::string::npos);
  EXPECT_EQ(checkOutputPath("/dev/null", true).error().code, IoErrc::OutputRefused);
}

TEST(AtomicOutputFile, TheFileAppearsOnlyWhenComplete) {
  const fs::path p = tempDir() / "whole.csv";
  fs::remove(p);
  auto f = AtomicOutputFile::create(p, false);
  ASSERT_TRUE(f.ok()) << f.error().message;
  f->stream() << "a,b\n1,2\n";
  EXPECT_FALSE(fs::exists(p)) << "not visible before commit";
  ASSERT_TRUE(f->commit().ok());
  EXPECT_EQ(readAll(p), "a,b\n1,2\n");
  // Not committed (an error on the way): no file, no temporary.
  const fs::path q = tempDir() / "abandoned.csv";
  fs::remove(q);
  {
    auto g = AtomicOutputFile::create(q, false);
    ASSERT_TRUE(g.ok());
    g->stream() << "partial";
  }
  EXPECT_FALSE(fs::exists(q));
  for (const auto& e : fs::directory_iterator(tempDir()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  // Replacing needs overwrite, also when the file appears between create() and commit().
  auto h = AtomicOutputFile::create(p, false);
  EXPECT_FALSE(h.ok());
  auto k = AtomicOutputFile::create(q, false);
  ASSERT_TRUE(k.ok());
  std::ofstream(q) << "someone else";
  const Status st = k->commit();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, IoErrc::OutputExists);
  EXPECT_EQ(readAll(q), "someone else");
}

TEST(AtomicOutputFile, AFailedWriteLeavesTheOldFileAndSaysWhy) {
  const fs::path p = tempDir() / "limited.csv";
  std::ofstream(p) << "previous content";
  // A child with a 64 KiB file-size limit (as a full disk: write() fails) writes 1 MB.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{64 * 1024, 64 * 1024};
    setrlimit(RLIMIT_FSIZE, &lim);
    auto f = AtomicOutputFile::create(p, true);
    if (!f.ok()) _exit(3);
    for (int i = 0; i < 100000 && f->good(); ++i) f->stream() << "0123456789\n";
    const Status st = f->commit();
    if (st.ok()) _exit(4);
    if (st.error().message.find("limited.csv") == std::string::npos) _exit(5);
    if (st.error().message.find("File too large") == std::string::npos) _exit(6);
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "3 create, 4 committed, 5/6 message";
  EXPECT_EQ(readAll(p), "previous content") << "not replaced by a truncated file";
}
