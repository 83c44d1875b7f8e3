#include "mtp/runtime/RunRecorder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "mtp/command/PathGenerators.h"
#include "mtp/io/IoErrc.h"
#include "mtp/io/RunFileReader.h"
#include "mtp/runtime/Simulation.h"

using namespace mtp;

TEST(RunRecorder, RecordsEveryTickFrameAndTargetChangeOfASimulatedRun) {
  const auto file = std::filesystem::temp_directory_path() / "mtp_run_recorder_test.mtprun";
  std::filesystem::remove(file);
  const mtp::Setup setup = defaultSetup();
  RunConfig cfg;
  cfg.path = linePath(600, 300, 1000);
  cfg.vision = VisionMode::Model;
  auto rec = RunRecorder::open(file, setup, cfg, "test", "0000", {{"seed", 1}});
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  std::size_t ticks = 0, frames = 0, targetChanges = 0;
  TargetPlacement last{-1, -1};
  auto summary = runSimulation(setup, cfg,
                               SimulationObservers{[&](const TickSample& t) {
                                                     ++ticks;
                                                     if (!(t.target == last)) ++targetChanges;
                                                     last = t.target;
                                                     (*rec)->onTick(t);
                                                   },
                                                   [&](const FrameSample& f) {
                                                     ++frames;
                                                     (*rec)->onFrame(f);
                                                   },
                                                   {},
                                                   {}});
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  ASSERT_TRUE((*rec)->finish(*summary, {{"max_dev_um", summary->maxDevUm}}).ok());

  auto reader = RunFileReader::open(file);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  EXPECT_EQ(reader->summary().status, summary->completed ? RunStatus::Success : RunStatus::Failed);
  EXPECT_EQ(reader->summary().samples, static_cast<std::int64_t>(ticks));
  EXPECT_EQ(reader->summary().frames, static_cast<std::int64_t>(frames));
  EXPECT_EQ(reader->summary().targets, static_cast<std::int64_t>(targetChanges));
  EXPECT_GT(targetChanges, 1u);
  EXPECT_EQ(reader->summary().path_name, cfg.path.name);
  auto t = reader->ticks();
  ASSERT_TRUE(t.ok());
  ASSERT_EQ(t->size(), ticks);
  EXPECT_DOUBLE_EQ(t->front().t_s, 0.0);
  EXPECT_NEAR(t->back().t_s, static_cast<double>(ticks - 1) * 1e-3, 1e-6);
  std::filesystem::remove(file);
}

// A fault is an event at the tick it fired, and the ticks go on after it (the stage coasting).
TEST(RunRecorder, RecordsTheFaultEventWithItsTimeAndTheTicksAfterIt) {
  const auto file = std::filesystem::temp_directory_path() / "mtp_run_recorder_fault_test.mtprun";
  std::filesystem::remove(file);
  const mtp::Setup setup = defaultSetup();
  RunConfig cfg;
  cfg.path = linePath(600, 300, 1000);
  cfg.vision = VisionMode::Model;
  cfg.safety.followingErrorUm = 0.2;  // tighter than the measurement noise
  auto rec = RunRecorder::open(file, setup, cfg, "test", "0000", {});
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  std::int64_t t0 = -1, faultNs = -1;
  std::size_t ticks = 0;
  SimulationObservers obs;
  obs.tick = [&](const TickSample& t) {
    if (t0 < 0) t0 = t.tNs;
    if (t.faults != 0 && faultNs < 0) faultNs = t.tNs;
    ++ticks;
    (*rec)->onTick(t);
  };
  auto summary = runSimulation(setup, cfg, obs);
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  ASSERT_TRUE((*rec)->finish(*summary, {}).ok());
  ASSERT_GE(faultNs, 0);
  auto reader = RunFileReader::open(file);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  EXPECT_EQ(reader->summary().status, RunStatus::Failed);
  auto events = reader->events();
  ASSERT_TRUE(events.ok());
  int faults = 0;
  for (const EventRecord& e : *events) {
    if (e.kind != "fault") continue;
    ++faults;
    EXPECT_NEAR(e.t_s, static_cast<double>(faultNs - t0) * 1e-9, 1e-9);
    EXPECT_NE(e.text.find(toString(summary->faults.front())), std::string::npos) << e.text;
  }
  EXPECT_EQ(faults, 1);
  auto t = reader->ticks();
  ASSERT_TRUE(t.ok());
  ASSERT_EQ(t->size(), ticks);
  EXPECT_GT(t->back().t_s, static_cast<double>(faultNs - t0) * 1e-9 + 0.09) << "ticks after the fault";
  std::filesystem::remove(file);
}

namespace {

/// A short simulated run recorded to `file` with `beforeFinish` called on the recorder first.
RunFileReader recordRun(const std::filesystem::path& file, const std::function<void(RunRecorder&)>& beforeFinish,
                        const std::function<bool(std::uint64_t)>& stopAt = {}, const std::string& stopReason = "") {
  std::filesystem::remove(file);
  const mtp::Setup setup = defaultSetup();
  RunConfig cfg;
  cfg.path = linePath(600, 300, 1000);
  cfg.vision = VisionMode::Model;
  auto rec = RunRecorder::open(file, setup, cfg, "test", "0000");
  EXPECT_TRUE(rec.ok()) << rec.error().message;
  SimulationObservers obs;
  obs.tick = [&](const TickSample& t) { (*rec)->onTick(t); };
  obs.frame = [&](const FrameSample& f) { (*rec)->onFrame(f); };
  obs.stopAt = stopAt;
  auto summary = runSimulation(setup, cfg, obs);
  EXPECT_TRUE(summary.ok());
  beforeFinish(**rec);
  EXPECT_TRUE((*rec)->finish(*summary, {{"ticks", summary->ticks}}, stopReason).ok());
  auto reader = RunFileReader::open(file);
  EXPECT_TRUE(reader.ok()) << reader.error().message;
  return std::move(*reader);
}

}  // namespace

TEST(RunRecorder, DroppedTicksAreRecordedAndTheRecordDoesNotReadAsComplete) {
  const auto file = std::filesystem::temp_directory_path() / "mtp_run_recorder_drops.mtprun";
  RunFileReader r = recordRun(file, [](RunRecorder& rec) {
    rec.onTicksDropped(0);  // nothing lost: no event
    rec.onTicksDropped(8200);
    rec.onTicksDropped(3);
    EXPECT_EQ(rec.ticksDropped(), 8203u);
  });
  EXPECT_EQ(r.summary().status, RunStatus::Failed) << "a record with a gap is not a success";
  EXPECT_NE(r.summary().reason.find("8203"), std::string::npos) << r.summary().reason;
  int dropEvents = 0;
  const auto events = r.events();
  ASSERT_TRUE(events.ok());
  for (const EventRecord& e : events.value()) {
    if (e.kind != "ticks_dropped") continue;
    ++dropEvents;
    EXPECT_TRUE(nlohmann::json::parse(e.text).contains("count")) << e.text;
  }
  EXPECT_EQ(dropEvents, 2);
  std::filesystem::remove(file);
}

TEST(RunRecorder, AStoppedRunReadsStoppedWithItsReason) {
  const auto file = std::filesystem::temp_directory_path() / "mtp_run_recorder_stop.mtprun";
  RunFileReader r = recordRun(
      file, [](RunRecorder&) {}, [](std::uint64_t k) { return k >= 200; }, "stopped by SIGTERM");
  EXPECT_EQ(r.summary().status, RunStatus::Stopped);
  EXPECT_EQ(r.summary().reason, "stopped by SIGTERM");
  EXPECT_LT(r.summary().samples, 400) << "the loop stopped at the request";
  std::filesystem::remove(file);
}

TEST(RunRecorder, RefusesAnExistingFileByDefault) {
  const auto file = std::filesystem::temp_directory_path() / "mtp_run_recorder_exists.mtprun";
  std::ofstream(file) << "precious";
  RunConfig cfg;
  cfg.path = linePath(600, 300, 1000);
  auto rec = RunRecorder::open(file, defaultSetup(), cfg, "test", "0000");
  ASSERT_FALSE(rec.ok());
  EXPECT_EQ(rec.error().code, IoErrc::RunFileExists);
  std::ifstream in(file);
  std::string content;
  in >> content;
  EXPECT_EQ(content, "precious");
  std::filesystem::remove(file);
}

TEST(RunRecorder, FrameRecordCarriesTheEstimatorsSigmaOnlyWhenReported) {
  FrameSample f;
  f.exposureMidNs = 2'000'000;
  f.valid = true;
  f.measured = {12.5, -3.0, 0.01};
  f.sigmaXUm = 0.06;
  f.sigmaYUm = 0.05;
  f.sigmaThetaRad = 4e-6;
  const FrameRecord r = RunRecorder::toRecord(f, 0);
  EXPECT_DOUBLE_EQ(r.sigma_x_um, 0.06);
  EXPECT_DOUBLE_EQ(r.sigma_y_um, 0.05);
  EXPECT_DOUBLE_EQ(r.sigma_theta_rad, 4e-6);
  f.sigmaXUm = f.sigmaYUm = f.sigmaThetaRad = 0;  // the model vision reports none
  const FrameRecord none = RunRecorder::toRecord(f, 0);
  EXPECT_TRUE(std::isnan(none.sigma_x_um) && std::isnan(none.sigma_y_um) && std::isnan(none.sigma_theta_rad));
}
