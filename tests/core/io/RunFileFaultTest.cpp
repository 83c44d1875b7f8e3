// Run files under faults: what is at the path, live runs, crashed runs with a reused PID, write
// errors, readers at the end of a run, hostile JSON inside a run file.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <sqlite3.h>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "mtp/io/IoErrc.h"
#include "mtp/io/RunFileReader.h"
#include "mtp/io/RunFileWriter.h"

namespace fs = std::filesystem;
using namespace mtp;

namespace {

fs::path tempRun(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("mtp-runfile-fault-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::error_code ec;
  for (const char* s : {"", "-wal", "-shm", "-journal"}) fs::remove_all(p.string() + s, ec);
  return p;
}

RunProvenance provenance() {
  RunProvenance p;
  p.kind = "trajectory";
  p.protocol = "hybrid";
  p.path_name = "line";
  return p;
}

TickRecord tick(int i) {
  TickRecord t;
  t.t_s = i * 1e-3;
  t.x.desired_um = i;
  return t;
}

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// Runs `sql` on `path` with a plain read-write connection (another "process" in the test).
void execSql(const fs::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
}

}  // namespace

TEST(RunFileFaults, RefusesDirectoriesDanglingLinksAndOtherFiles) {
  const fs::path dir = tempRun("a-directory.mtprun");
  fs::create_directories(dir);
  auto w = RunFileWriter::open(dir, provenance(), {.overwrite = true});
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().code, IoErrc::RunFileRefused);
  EXPECT_NE(w.error().message.find("a-directory.mtprun"), std::string::npos) << w.error().message;
  EXPECT_TRUE(fs::is_directory(dir)) << "an empty directory at the path stays";

  const fs::path link = tempRun("dangling.mtprun");
  const fs::path target = tempRun("nowhere-target.mtprun");
  fs::create_symlink(target, link);
  auto w2 = RunFileWriter::open(link, provenance());
  ASSERT_FALSE(w2.ok());
  EXPECT_EQ(w2.error().code, IoErrc::RunFileRefused);
  EXPECT_FALSE(fs::exists(target)) << "the link is not followed";
  fs::remove(link);
}

TEST(RunFileFaults, ALiveRunIsNeverTouchedEvenWithOverwrite) {
  const fs::path path = tempRun("live.mtprun");
  auto w = RunFileWriter::open(path, provenance());
  ASSERT_TRUE(w.ok()) << w.error().message;
  for (int i = 0; i < 500; ++i) (*w)->appendTick(tick(i));
  ASSERT_TRUE((*w)->flush().ok());
  EXPECT_TRUE(RunFileWriter::isLive(path));

  auto other = RunFileWriter::open(path, provenance(), {.overwrite = true});
  ASSERT_FALSE(other.ok());
  EXPECT_EQ(other.error().code, IoErrc::RunFileBusy);
  EXPECT_NE(other.error().message.find("live.mtprun"), std::string::npos);

  for (int i = 500; i < 1000; ++i) (*w)->appendTick(tick(i));
  ASSERT_TRUE((*w)->finish(RunStatus::Success).ok());
  EXPECT_FALSE(RunFileWriter::isLive(path));
  auto r = RunFileReader::open(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->summary().status, RunStatus::Success);
  EXPECT_EQ(r->summary().samples, 1000) << "the live run kept every tick";

  // Finished: now it may be replaced on request, and the replacement is a fresh run.
  auto again = RunFileWriter::open(path, provenance(), {.overwrite = true});
  ASSERT_TRUE(again.ok()) << again.error().message;
  ASSERT_TRUE((*again)->finish(RunStatus::Success).ok());
  EXPECT_EQ(RunFileReader::open(path)->summary().samples, 0);
}

TEST(RunFileFaults, ACrashedRunReadsInterruptedEvenWhenItsPidIsReused) {
  const fs::path path = tempRun("crashed.mtprun");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto w = RunFileWriter::open(path, provenance(), {.commit_interval_s = 0.01});
    if (!w.ok()) _exit(3);
    for (int i = 0; i < 100; ++i) (*w)->appendTick(tick(i));
    if (!(*w)->flush().ok()) _exit(4);
    raise(SIGKILL);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  // The dead writer's PID now belongs to a live process (this one), as after PID reuse.
  execSql(path, "UPDATE run SET pid = " + std::to_string(getpid()) + " WHERE id = 1");
  auto r = RunFileReader::open(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->summary().status, RunStatus::Interrupted);
  EXPECT_EQ(r->summary().samples, 100);
}

TEST(RunFileFaults, AFailedCommitEndsTheRecordAsFailedWithTheReason) {
  const fs::path path = tempRun("locked.mtprun");
  auto w = RunFileWriter::open(path, provenance(), {.commit_interval_s = 0.01});
  ASSERT_TRUE(w.ok()) << w.error().message;
  for (int i = 0; i < 100; ++i) (*w)->appendTick(tick(i));
  ASSERT_TRUE((*w)->flush().ok());
  EXPECT_FALSE((*w)->failed());
  // Another process takes the write lock and keeps it past the writer's busy timeout.
  sqlite3* other = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &other), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(other, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
  for (int i = 100; i < 200; ++i) (*w)->appendTick(tick(i));
  for (int k = 0; k < 3000 && !(*w)->failed(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE((*w)->failed()) << "the lost batch is seen at once, not at the end";
  EXPECT_FALSE((*w)->error().ok());
  sqlite3_exec(other, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(other);

  const Status st = (*w)->finish(RunStatus::Success);
  ASSERT_FALSE(st.ok()) << "a lost batch is an error";
  EXPECT_NE(st.error().message.find("locked.mtprun"), std::string::npos) << st.error().message;
  EXPECT_EQ(st.error().message.find("not an error"), std::string::npos) << st.error().message;
  auto r = RunFileReader::open(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->summary().status, RunStatus::Failed);
  EXPECT_NE(r->summary().reason.find("locked"), std::string::npos) << r->summary().reason;
  EXPECT_EQ(r->summary().samples, 100);
}

TEST(RunFileFaults, AnIdleReaderDoesNotKeepTheRunOutOfItsFile) {
  const fs::path path = tempRun("idle-reader.mtprun");
  auto w = RunFileWriter::open(path, provenance());
  ASSERT_TRUE(w.ok());
  for (int i = 0; i < 3000; ++i) (*w)->appendTick(tick(i));
  ASSERT_TRUE((*w)->flush().ok());
  auto reader = RunFileReader::open(path);  // open (a report of the live run), no transaction
  ASSERT_TRUE(reader.ok());
  ASSERT_TRUE((*w)->finish(RunStatus::Success).ok());
  EXPECT_TRUE((*w)->selfContained());
  // The .mtprun alone (as copied elsewhere, without -wal) holds the whole run.
  const fs::path copy = tempRun("idle-reader-copy.mtprun");
  std::ofstream(copy, std::ios::binary) << readBytes(path);
  auto c = RunFileReader::open(copy);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->summary().status, RunStatus::Success);
  EXPECT_EQ(c->summary().samples, 3000);
}

TEST(RunFileFaults, AReaderInATransactionAtTheEndDoesNotFailTheRun) {
  const fs::path path = tempRun("reader-txn.mtprun");
  auto w = RunFileWriter::open(path, provenance(), {.close_timeout_s = 0.3});
  ASSERT_TRUE(w.ok());
  for (int i = 0; i < 1000; ++i) (*w)->appendTick(tick(i));
  ASSERT_TRUE((*w)->flush().ok());
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "BEGIN; SELECT count(*) FROM ticks;", nullptr, nullptr, nullptr), SQLITE_OK);
  for (int i = 1000; i < 2000; ++i) (*w)->appendTick(tick(i));
  const Status st = (*w)->finish(RunStatus::Success);
  EXPECT_TRUE(st.ok()) << st.error().message;
  EXPECT_FALSE((*w)->selfContained()) << "the reader's snapshot keeps the last commits in the WAL";
  sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  auto r = RunFileReader::open(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->summary().status, RunStatus::Success);
  EXPECT_EQ(r->summary().samples, 2000);
}

TEST(RunFileFaults, DeeplyNestedJsonInARunFileIsRefusedNotRecursedInto) {
  const fs::path path = tempRun("nested.mtprun");
  auto w = RunFileWriter::open(path, provenance());
  ASSERT_TRUE(w.ok());
  ASSERT_TRUE((*w)->finish(RunStatus::Success).ok());
  const std::string deep = std::string(200000, '[') + std::string(200000, ']');
  execSql(path, "UPDATE run SET profile = '" + deep + "', parameters = '" + deep + "' WHERE id = 1");
  auto r = RunFileReader::open(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const RunProvenance copy = r->provenance();  // copying a deep document recursed once per level
  EXPECT_EQ(copy, r->provenance());
  EXPECT_TRUE(r->provenance().profile.is_object()) << "refused, read as empty";
  EXPECT_TRUE(r->provenance().parameters.empty());
  EXPECT_EQ(r->summary().status, RunStatus::Success);
}

TEST(RunFileFaults, CreationLeavesNoPartialFileAtThePath) {
  // A writer that cannot finish creating (its folder is gone) leaves nothing behind.
  const fs::path path = tempRun("gone") / "run.mtprun";
  auto w = RunFileWriter::open(path, provenance());
  ASSERT_FALSE(w.ok());
  EXPECT_FALSE(fs::exists(path));
  // A successful one: only the run file (and its live WAL) next to it, no temporary.
  const fs::path ok = tempRun("created.mtprun");
  auto w2 = RunFileWriter::open(ok, provenance());
  ASSERT_TRUE(w2.ok()) << w2.error().message;
  ASSERT_TRUE((*w2)->finish(RunStatus::Success).ok());
  for (const auto& e : fs::directory_iterator(ok.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

// A foreign file with a recursive view for `ticks` made every count and read loop without end; a
// trigger or view is never in a run file we wrote, so the schema check refuses it at open.
TEST(RunFileFaults, ViewsAndTriggersAreRefusedAtOpen) {
  const fs::path path = tempRun("view.mtprun");
  auto w = RunFileWriter::open(path, provenance());
  ASSERT_TRUE(w.ok());
  ASSERT_TRUE((*w)->finish(RunStatus::Success).ok());
  execSql(path,
          "DROP TABLE ticks; CREATE VIEW ticks AS WITH RECURSIVE c(seq) AS (SELECT 1 UNION ALL SELECT seq + 1 FROM c)"
          " SELECT seq FROM c");
  auto r = RunFileReader::open(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, IoErrc::RunFileForeign);
  EXPECT_NE(r.error().message.find("view 'ticks'"), std::string::npos) << r.error().message;

  const fs::path trig = tempRun("trigger.mtprun");
  auto w2 = RunFileWriter::open(trig, provenance());
  ASSERT_TRUE(w2.ok());
  ASSERT_TRUE((*w2)->finish(RunStatus::Success).ok());
  execSql(trig, "CREATE TRIGGER t AFTER INSERT ON events BEGIN DELETE FROM events; END");
  r = RunFileReader::open(trig);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("trigger 't'"), std::string::npos) << r.error().message;

  const fs::path missing = tempRun("missing.mtprun");
  auto w3 = RunFileWriter::open(missing, provenance());
  ASSERT_TRUE(w3.ok());
  ASSERT_TRUE((*w3)->finish(RunStatus::Success).ok());
  execSql(missing, "DROP TABLE frames");
  r = RunFileReader::open(missing);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("no table 'frames'"), std::string::npos) << r.error().message;
}
