// Run files: round trip, status, kill -9 recovery, damaged/foreign files, read-only reading.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <sqlite3.h>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "mtp/io/IoErrc.h"
#include "mtp/io/RunFileReader.h"
#include "mtp/io/RunFileWriter.h"
#include "mtp/io/Setup.h"

namespace fs = std::filesystem;
using namespace mtp;

namespace {

fs::path tempRun(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("mtp-runfile-test-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  for (const char* s : {"", "-wal", "-shm", "-journal"}) fs::remove(p.string() + s);
  return p;
}

RunProvenance provenance() {
  RunProvenance p;
  p.program_version = "0.1.0";
  p.git_hash = "abc123";
  p.kind = "trajectory";
  p.protocol = "hybrid";
  p.path_name = "hysteresis.json";
  p.profile = toJson(defaultSetup());
  p.profile["controller"] = {{"kp", 5.0}};
  p.calibration_ids = {"magnification-2026-12-01", "motor-arx-7"};
  p.parameters = {{"rate_hz", 1000}};
  return p;
}

TickRecord tick(int i, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 10.0);
  TickRecord t;
  t.t_s = i * 1e-3;
  for (int a = 0; a < 2; ++a) {
    AxisTick& x = t.axis(a);
    x.reference_um = n(rng);
    x.model_um = n(rng);
    x.measured_um = n(rng);
    x.correction_um = n(rng);
    x.voltage_v = n(rng) / 10;
    x.encoder_um = i * 0.7 - 3 + a;
    x.desired_um = n(rng);
    x.feedback_um = n(rng);
    x.true_um = (i % 3 == 0) ? kRunNotAvailable : n(rng);
    x.predictor_error_um = (i % 5 == 0) ? kRunNotAvailable : n(rng) * 1e-2;
  }
  t.theta_measured_rad = n(rng) * 1e-4;
  t.theta_true_rad = (i % 2 == 0) ? kRunNotAvailable : n(rng) * 1e-4;
  t.quality = 0.5;
  return t;
}

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

TEST(RunFile, RoundTripKeepsEveryRecordIdentical) {
  const fs::path path = tempRun("roundtrip.mtprun");
  std::mt19937 rng(42);
  std::vector<TickRecord> ticks;
  std::vector<FrameRecord> frames;
  std::vector<TargetRecord> targets;
  std::vector<EventRecord> events;
  for (int i = 0; i < 3000; ++i) ticks.push_back(tick(i, rng));
  for (int i = 0; i < 100; ++i) {
    FrameRecord f;
    f.t_s = i * 0.03 + 1e-9 * i;
    f.ready_t_s = f.t_s + 0.011;
    f.ok = i % 10 != 0;
    f.x_px = 319.5 + 0.1234567890123 * i;
    f.y_px = 239.5 - 0.01 * i;
    f.theta_rad = 1e-4 * i;
    f.x_um = f.x_px * 3.1;
    f.y_um = -f.y_px * 0.7;
    f.quality = f.ok ? 0.9 : kRunNotAvailable;
    f.residual_px = 0.02;
    f.iterations = i % 17;
    f.error = f.ok ? "" : "no_crosshair";
    if (f.ok && i % 3 != 0) {  // the estimator's σ and covariance; every third frame without (NaN)
      f.sigma_x_um = 0.05 + 1e-3 * i;
      f.sigma_y_um = 0.04 + 2e-3 * i;
      f.sigma_theta_rad = 5e-6 * (1 + i);
      f.cov_px = {1.8e-6 + 1e-8 * i, 2e-8, 1.1e-10, 1.7e-6, -3e-10 * i, 3.2e-11};
    }
    frames.push_back(f);
  }
  targets.push_back(TargetRecord{0.0, 1920, 512, 188160.0, 150528.0, 0.0, 12.5, -3.25, -1});
  targets.push_back(TargetRecord{1.5, 1923, 513, 188454.0, 150822.0, 0.01, 0.0, 0.0, 77});
  events.push_back(EventRecord{0.5, "parameter_change", R"({"kp": 6})"});
  events.push_back(EventRecord{2.0, "estop", "operator pressed stop — ünïcode"});

  auto w = RunFileWriter::open(path, provenance());
  ASSERT_TRUE(w.ok()) << w.error().message;
  RunFileWriter& writer = **w;
  const std::string uuid = writer.provenance().uuid;
  EXPECT_EQ(uuid.size(), 36u);
  for (std::size_t i = 0; i < 1000; ++i) writer.appendTick(ticks[i]);
  writer.appendTicks(std::vector<TickRecord>(ticks.begin() + 1000, ticks.end()));
  writer.appendFrames(std::vector<FrameRecord>(frames.begin(), frames.begin() + 50));
  for (std::size_t i = 50; i < frames.size(); ++i) writer.appendFrame(frames[i]);
  for (const auto& t : targets) writer.appendTarget(t);
  writer.appendEvent(events[0]);
  writer.appendEvent(events[1].t_s, events[1].kind, events[1].text);
  ASSERT_TRUE(writer.finish(RunStatus::Aborted, "operator stop").ok());
  EXPECT_FALSE(fs::exists(path.string() + "-wal")) << "a finished run is one file";

  auto r = RunFileReader::open(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const RunFileSummary& s = r->summary();
  EXPECT_EQ(s.status, RunStatus::Aborted);
  EXPECT_EQ(s.reason, "operator stop");
  EXPECT_EQ(s.samples, 3000);
  EXPECT_EQ(s.frames, 100);
  EXPECT_EQ(s.uuid, uuid);
  EXPECT_FALSE(s.stop_utc.empty());
  EXPECT_EQ(r->provenance(), writer.provenance());
  EXPECT_EQ(*r->ticks(), ticks);
  EXPECT_EQ(*r->frames(), frames);
  EXPECT_EQ(*r->targets(), targets);
  EXPECT_EQ(*r->events(), events);
  EXPECT_TRUE(std::isnan((*r->ticks())[0].x.true_um));
  EXPECT_TRUE(std::isnan((*r->ticks())[0].y.predictor_error_um)) << "not recorded stays not recorded";
  EXPECT_DOUBLE_EQ((*r->ticks())[1].x.predictor_error_um, ticks[1].x.predictor_error_um);
  EXPECT_DOUBLE_EQ((*r->frames())[1].sigma_y_um, frames[1].sigma_y_um);
  EXPECT_DOUBLE_EQ((*r->frames())[2].cov_px[4], frames[2].cov_px[4]);
  EXPECT_TRUE(std::isnan((*r->frames())[3].sigma_x_um)) << "no σ stays no σ";
  EXPECT_EQ(s.schema_version, RunFileWriter::kSchemaVersion);
  EXPECT_EQ(toJson(s)["status"], "aborted");
  EXPECT_EQ(toJson(s)["path"], "hysteresis.json");
}

TEST(RunFile, SchemaOneFileReadsThePredictorErrorAsNotRecorded) {
  // The fixture was written with schema version 1 (no predictor-error columns).
  auto r = RunFileReader::open(fs::path(MTP_SOURCE_DIR) / "tests/fixtures/runs/trajectory.mtprun");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->summary().schema_version, 1);
  auto ticks = r->ticks();
  ASSERT_TRUE(ticks.ok()) << ticks.error().message;
  ASSERT_FALSE(ticks->empty());
  for (const TickRecord& t : *ticks) {
    ASSERT_TRUE(std::isnan(t.x.predictor_error_um) && std::isnan(t.y.predictor_error_um)) << "never 0 shown as real";
    ASSERT_TRUE(std::isfinite(t.x.desired_um));
  }
  EXPECT_TRUE(std::isnan(predictorErrorRmsUm(*ticks)));
  // Nor the frames' σ and covariance (schema version 3): not recorded, never 0.
  auto frames = r->frames();
  ASSERT_TRUE(frames.ok()) << frames.error().message;
  ASSERT_FALSE(frames->empty());
  for (const FrameRecord& f : *frames) {
    ASSERT_TRUE(std::isnan(f.sigma_x_um) && std::isnan(f.sigma_y_um) && std::isnan(f.sigma_theta_rad));
    for (double c : f.cov_px) ASSERT_TRUE(std::isnan(c));
  }
}

TEST(RunFile, ProducersOnSeveralThreadsLoseNothing) {
  const fs::path path = tempRun("threads.mtprun");
  auto w = RunFileWriter::open(path, provenance(), {.commit_interval_s = 0.005});
  ASSERT_TRUE(w.ok());
  RunFileWriter& writer = **w;
  std::jthread control([&] {
    for (int i = 0; i < 5000; ++i) {
      TickRecord t;
      t.t_s = i;
      writer.appendTick(t);
    }
  });
  std::jthread vision([&] {
    for (int i = 0; i < 500; ++i) {
      FrameRecord f;
      f.t_s = i;
      writer.appendFrame(f);
    }
  });
  control.join();
  vision.join();
  ASSERT_TRUE(writer.finish(RunStatus::Success).ok());
  auto r = RunFileReader::open(path);
  ASSERT_TRUE(r.ok());
  auto ticks = *r->ticks();
  ASSERT_EQ(ticks.size(), 5000u);
  for (int i = 0; i < 5000; ++i) ASSERT_EQ(ticks[static_cast<std::size_t>(i)].t_s, i) << "order kept per producer";
  EXPECT_EQ(r->summary().frames, 500);
  EXPECT_EQ(r->summary().status, RunStatus::Success);
}

TEST(RunFile, LiveRunIsReadableAfterFlushAndReadsAsRunning) {
  const fs::path path = tempRun("live.mtprun");
  auto w = RunFileWriter::open(path, provenance());
  ASSERT_TRUE(w.ok());
  std::mt19937 rng(1);
  for (int i = 0; i < 10; ++i) (*w)->appendTick(tick(i, rng));
  ASSERT_TRUE((*w)->flush().ok());
  {
    auto r = RunFileReader::open(path);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->summary().status, RunStatus::Running);
    EXPECT_EQ(r->summary().samples, 10);
    EXPECT_TRUE(r->summary().stop_utc.empty());
  }
  w->reset();  // destroyed without finish()
  auto r = RunFileReader::open(path);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->summary().status, RunStatus::Interrupted);
  EXPECT_EQ(r->summary().samples, 10);
}

TEST(RunFile, RefusesToOverwriteUnlessAsked) {
  const fs::path path = tempRun("exists.mtprun");
  std::ofstream(path) << "x";
  auto w = RunFileWriter::open(path, provenance());
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().code, IoErrc::RunFileExists);
  auto w2 = RunFileWriter::open(path, provenance(), {.overwrite = true});
  ASSERT_TRUE(w2.ok()) << w2.error().message;
  EXPECT_TRUE((*w2)->finish(RunStatus::Success).ok());
}

TEST(RunFile, KilledWriterLeavesReadableInterruptedRun) {
  const fs::path path = tempRun("killed.mtprun");
  int pipeFd[2];
  ASSERT_EQ(pipe(pipeFd), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Child: a writer that never finishes; tells the parent once 2000 ticks are committed.
    close(pipeFd[0]);
    auto w = RunFileWriter::open(path, provenance(), {.commit_interval_s = 0.01});
    if (!w.ok()) _exit(3);
    std::mt19937 rng(7);
    for (int i = 0;; ++i) {
      (*w)->appendTick(tick(i, rng));
      if (i % 100 == 99) (*w)->appendEvent(i * 1e-3, "info", "tick " + std::to_string(i));
      if (i == 1999) {
        if (!(*w)->flush().ok()) _exit(4);
        const char c = 'k';
        if (write(pipeFd[1], &c, 1) != 1) _exit(5);
      }
      if (i % 50 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  close(pipeFd[1]);
  char c = 0;
  ASSERT_EQ(read(pipeFd[0], &c, 1), 1) << "child writer failed";
  close(pipeFd[0]);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // let it write (and commit) more
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));

  const std::string mainBefore = readBytes(path);
  const std::string walBefore = readBytes(path.string() + "-wal");
  auto r = RunFileReader::open(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->summary().status, RunStatus::Interrupted);
  EXPECT_TRUE(r->summary().stop_utc.empty());
  ASSERT_GE(r->summary().samples, 2000);
  auto ticks = *r->ticks();
  std::mt19937 rng(7);
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    ASSERT_EQ(ticks[i], tick(static_cast<int>(i), rng)) << "committed prefix intact at tick " << i;
  }
  EXPECT_GE(r->events()->size(), 20u);
  EXPECT_EQ(r->provenance().path_name, "hysteresis.json");
  EXPECT_EQ(readBytes(path), mainBefore) << "reading must not change the run file";
  EXPECT_EQ(readBytes(path.string() + "-wal"), walBefore) << "reading must not checkpoint the WAL";
}

TEST(RunFile, ReadingNeverModifiesTheFile) {
  const fs::path path = tempRun("readonly.mtprun");
  {
    auto w = RunFileWriter::open(path, provenance());
    ASSERT_TRUE(w.ok());
    std::mt19937 rng(3);
    for (int i = 0; i < 100; ++i) (*w)->appendTick(tick(i, rng));
    ASSERT_TRUE((*w)->finish(RunStatus::Success).ok());
  }
  const std::string before = readBytes(path);
  const auto mtime = fs::last_write_time(path);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  {
    auto r = RunFileReader::open(path);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->ticks()->size(), 100u);
    EXPECT_TRUE(r->events().ok());
  }
  EXPECT_EQ(readBytes(path), before);
  EXPECT_EQ(fs::last_write_time(path), mtime);
}

TEST(RunFile, DamagedOrForeignFilesGiveClearErrors) {
  const fs::path missing = tempRun("missing.mtprun");
  auto r0 = RunFileReader::open(missing);
  ASSERT_FALSE(r0.ok());
  EXPECT_EQ(r0.error().code, IoErrc::RunFileMissing);
  EXPECT_NE(r0.error().message.find("missing.mtprun"), std::string::npos);

  const fs::path empty = tempRun("empty.mtprun");
  std::ofstream(empty).close();
  EXPECT_EQ(RunFileReader::open(empty).error().code, IoErrc::RunFileNotSqlite);

  const fs::path text = tempRun("text.mtprun");
  std::ofstream(text) << std::string(5000, 'j') << "this is not a database";
  auto r1 = RunFileReader::open(text);
  ASSERT_FALSE(r1.ok());
  EXPECT_EQ(r1.error().code, IoErrc::RunFileNotSqlite);
  EXPECT_NE(r1.error().message.find("not an MTP run file"), std::string::npos);

  const fs::path foreign = tempRun("foreign.sqlite");
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(foreign.c_str(), &db), SQLITE_OK);
    sqlite3_exec(db, "CREATE TABLE t(a); INSERT INTO t VALUES (1);", nullptr, nullptr, nullptr);
    sqlite3_close(db);
  }
  EXPECT_EQ(RunFileReader::open(foreign).error().code, IoErrc::RunFileForeign);

  // A run file from a newer program.
  const fs::path newer = tempRun("newer.mtprun");
  ASSERT_TRUE((*RunFileWriter::open(newer, provenance()))->finish(RunStatus::Success).ok());
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(newer.c_str(), &db), SQLITE_OK);
    sqlite3_exec(db, "PRAGMA user_version = 99;", nullptr, nullptr, nullptr);
    sqlite3_close(db);
  }
  auto r2 = RunFileReader::open(newer);
  ASSERT_FALSE(r2.ok());
  EXPECT_EQ(r2.error().code, IoErrc::RunFileNewer);
  EXPECT_NE(r2.error().message.find("99"), std::string::npos);

  // A truncated run file: header intact, pages missing.
  const fs::path big = tempRun("big.mtprun");
  {
    auto w = RunFileWriter::open(big, provenance());
    std::mt19937 rng(5);
    for (int i = 0; i < 5000; ++i) (*w)->appendTick(tick(i, rng));
    ASSERT_TRUE((*w)->finish(RunStatus::Success).ok());
  }
  const fs::path cut = tempRun("truncated.mtprun");
  {
    const std::string bytes = readBytes(big);
    std::ofstream out(cut, std::ios::binary);
    out << bytes.substr(0, bytes.size() / 3);
  }
  auto r3 = RunFileReader::open(cut);
  if (r3.ok()) {
    auto t = r3->ticks();
    ASSERT_FALSE(t.ok()) << "truncated ticks must not read as complete";
    EXPECT_EQ(t.error().code, IoErrc::RunFileDamaged);
  } else {
    EXPECT_TRUE(r3.error().code == IoErrc::RunFileDamaged || r3.error().code == IoErrc::RunFileNotSqlite)
        << r3.error().name();
  }
}
