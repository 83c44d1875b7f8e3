#include "mtp/runtime/RunRecorder.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "mtp/command/PathGenerators.h"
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
