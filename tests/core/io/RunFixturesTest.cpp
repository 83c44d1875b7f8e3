// Fixture run files in tests/fixtures/runs/ (used by the report and run-info tests).
// Regenerate (deterministic data, seeded) with:
//   io_tests --gtest_also_run_disabled_tests --gtest_filter=RunFixtures.DISABLED_Generate
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "mtp/io/RunFileReader.h"
#include "mtp/io/RunFileWriter.h"
#include "mtp/io/Setup.h"

namespace fs = std::filesystem;
using namespace mtp;

namespace {

const fs::path kDir = fs::path(MTP_SOURCE_DIR) / "tests/fixtures/runs";
constexpr double kUmPerPx = 5.6 * 7.6641;  // default set-up: CCD px → LCD µm

RunProvenance base(const std::string& kind, const std::string& name, int n) {
  RunProvenance p;
  p.program_version = "0.1.0";
  p.git_hash = "fixture";
  p.kind = kind;
  p.protocol = "hybrid";
  p.path_name = name;
  p.profile = toJson(defaultSetup());
  p.profile["controller"] = {{"rate_hz", 1000},
                             {"pid", {{"kp", 5.0}, {"ti_min", 0.01}, {"td_min", 0.05}}},
                             {"lead_lag", {{"gain", 1.0}, {"lag_min", 0.005}, {"lead_min", 0.0}}}};
  p.calibration_ids = {"magnification-fixture"};
  p.host = "fixture-host";
  p.uuid = "00000000-0000-4000-8000-00000000000" + std::to_string(n);
  p.start_utc = "2026-12-13T00:00:0" + std::to_string(n) + ".000Z";
  return p;
}

std::unique_ptr<RunFileWriter> create(const std::string& file, RunProvenance p) {
  auto w = RunFileWriter::open(kDir / file, std::move(p), {.overwrite = true});
  if (!w.ok()) ADD_FAILURE() << w.error().message;
  return w.ok() ? std::move(*w) : nullptr;
}

FrameRecord frameAt(double t, double xUm, double yUm, double thetaRad) {
  FrameRecord f;
  f.t_s = t;
  f.ready_t_s = t + 0.012;
  f.ok = true;
  f.x_um = xUm;
  f.y_um = yUm;
  f.theta_rad = thetaRad;
  f.x_px = 319.5 + xUm / kUmPerPx;
  f.y_px = 239.5 + yUm / kUmPerPx;
  f.quality = 0.95;
  f.residual_px = 0.03;
  f.iterations = 4;
  return f;
}

/// Square path, 2 mm side, 2 s at 1 kHz; the stage lags 15 ms and carries a geometric error;
/// vision at 30 Hz with 40 ms delay; Smith predictor model with a slow drift.
void trajectory() {
  auto w = create("trajectory.mtprun", base("trajectory", "square-2mm", 1));
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.3);
  auto desired = [](double t, double& x, double& y) {
    const double s = std::clamp(t / 2.0, 0.0, 1.0) * 4.0;  // side units
    const int side = std::min(3, static_cast<int>(s));
    const double f = (s - side) * 2000.0;
    const double xs[] = {f, 2000.0, 2000.0 - f, 0.0};
    const double ys[] = {0.0, f, 2000.0, 2000.0 - f};
    x = xs[side];
    y = ys[side];
  };
  double heldX = 0, heldY = 0, corrX = 0, corrY = 0;
  double nextFrame = 0.0;
  for (int i = 0; i <= 2200; ++i) {
    const double t = i * 1e-3;
    TickRecord k;
    k.t_s = t;
    double dx = 0, dy = 0, ax = 0, ay = 0;
    desired(t, dx, dy);
    desired(t - 0.015, ax, ay);
    ax += 6.0 * std::sin(ay / 400.0) + (t > 1.5 && t < 1.7 ? 35.0 * std::sin((t - 1.5) * std::numbers::pi / 0.2) : 0.0);
    ay += 4.0 * std::cos(ax / 500.0);
    const double mx = ax - 2.0 - 0.5 * t, my = ay + 1.0 + 0.3 * t;  // model drifts from the plant
    if (t >= nextFrame + 0.04) {                                    // a measurement arrives 40 ms after its exposure
      double ex = 0, ey = 0;
      desired(nextFrame - 0.015, ex, ey);
      heldX = ex + noise(rng);
      heldY = ey + noise(rng);
      corrX = heldX - (ex - 2.0 - 0.5 * nextFrame);
      corrY = heldY - (ey + 1.0 + 0.3 * nextFrame);
      w->appendFrame(frameAt(nextFrame, heldX, heldY, 1e-4 * noise(rng)));
      nextFrame += 1.0 / 30.0;
    }
    const double vals[2][3] = {{dx, ax, mx}, {dy, ay, my}};
    const double held[2] = {heldX, heldY}, corr[2] = {corrX, corrY};
    for (int a = 0; a < 2; ++a) {
      AxisTick& x = k.axis(a);
      x.desired_um = vals[a][0];
      x.reference_um = vals[a][0];
      x.true_um = vals[a][1];
      x.model_um = vals[a][2];
      x.measured_um = held[a];
      x.correction_um = corr[a];
      x.feedback_um = x.model_um + x.correction_um;
      x.encoder_um = vals[a][1] + 0.2 * std::sin(t * 40);
      x.voltage_v = std::clamp(0.004 * (x.desired_um - x.feedback_um), -10.0, 10.0);
    }
    k.quality = 0.95;
    w->appendTick(k);
    if (i % 500 == 0) {
      w->appendTarget(
          TargetRecord{t, 3 * (640 + static_cast<int>(dx / 294)), 512 + static_cast<int>(dy / 294), dx, dy});
    }
  }
  w->appendEvent(0.0, "phase", "trajectory start");
  w->appendEvent(1.0, "parameter_change", R"({"pid.kp": 5.0})");
  ASSERT_TRUE(w->finish(RunStatus::Success).ok());
}

/// Static target, 100 frames (Table 4.5: r = 6σ = 0.93 µm, 2.16 µm, 0.001368 rad).
void resolution() {
  auto p = base("resolution", "resolution-100", 2);
  p.parameters = {{"samples", 100}};
  auto w = create("resolution.mtprun", p);
  std::mt19937 rng(22);
  std::normal_distribution<double> nx(0.0, 0.93 / 6), ny(0.0, 2.16 / 6), nt(0.0, 0.001368 / 6);
  for (int i = 0; i < 100; ++i) w->appendFrame(frameAt(i / 30.0, 12.0 + nx(rng), -7.0 + ny(rng), 0.002 + nt(rng)));
  w->appendTarget(TargetRecord{0.0, 1920, 512, 188160.0, 150528.0});
  ASSERT_TRUE(w->finish(RunStatus::Success).ok());
}

/// 11 steps of one LCD pixel along X, 10 frames each (Table 4.2, Fig 4.13: slope 0.99439).
void displacement() {
  auto p = base("displacement", "displacement-x-10px", 3);
  p.parameters = {{"axis", "x"}, {"pitch_um", 294.0}, {"samples_per_step", 10}};
  auto w = create("displacement.mtprun", p);
  std::mt19937 rng(33);
  std::normal_distribution<double> n(0.0, 0.15);
  for (int k = 0; k <= 10; ++k) {
    const double t0 = k * 0.5;
    w->appendTarget(TargetRecord{t0, 3 * (640 + k), 512, (640 + k) * 294.0, 512 * 294.0});
    for (int j = 0; j < 10; ++j) {
      w->appendFrame(frameAt(t0 + 0.1 + j / 30.0, -1470.0 + 0.99439 * k * 294.0 + n(rng), 3.0 + n(rng), n(rng) * 1e-3));
    }
  }
  ASSERT_TRUE(w->finish(RunStatus::Success).ok());
}

/// ISO 230-2 style: 5 targets on X and Y, 2 bidirectional cycles with 150 µm overshoot at the
/// reversals, 40 ms move + 60 ms dwell per position.
void pointToPoint() {
  auto p = base("point_to_point", "p2p-5x2", 4);
  p.parameters = {{"targets_um", {0, 500, 1000, 1500, 2000}}, {"cycles", 2}};
  auto w = create("point_to_point.mtprun", p);
  std::mt19937 rng(44);
  std::normal_distribution<double> n(0.0, 0.4);
  std::vector<double> seq;
  for (int c = 0; c < 2; ++c) {
    for (double v : {0.0, 500.0, 1000.0, 1500.0, 2000.0, 2150.0}) seq.push_back(v);
    for (double v : {2000.0, 1500.0, 1000.0, 500.0, 0.0, -150.0}) seq.push_back(v);
  }
  double prev = -200.0, prevErrX = 0, prevErrY = 0;
  int i = 0;
  for (std::size_t s = 0; s < seq.size(); ++s) {
    const double target = seq[s];
    const double dir = target > prev ? 1.0 : (target < prev ? -1.0 : 0.0);
    double errX = 0.002 * target + 0.9 * dir + n(rng), errY = -0.001 * target + 0.6 * dir + n(rng);
    for (int j = 0; j < 100; ++j, ++i) {
      TickRecord k;
      k.t_s = i * 1e-3;
      const double f = std::min(1.0, (j + 1) / 40.0);
      const double d = prev + (target - prev) * f;
      for (int a = 0; a < 2; ++a) {
        AxisTick& x = k.axis(a);
        x.desired_um = d;
        x.reference_um = d;
        x.true_um = d + (a == 0 ? prevErrX * (1 - f) + errX * f : prevErrY * (1 - f) + errY * f);
        x.measured_um = x.true_um + 0.1 * n(rng);
        x.model_um = x.true_um;
        x.feedback_um = x.measured_um;
        x.encoder_um = d;
        x.voltage_v = j < 40 ? 2.0 * dir : 0.0;
      }
      w->appendTick(k);
    }
    prev = target;
    prevErrX = errX;
    prevErrY = errY;
  }
  ASSERT_TRUE(w->finish(RunStatus::Success).ok());
}

/// A crashed run: 300 ticks committed, status still "running", writer gone (pid 0).
void interrupted() {
  auto w = create("interrupted.mtprun", base("trajectory", "line-1mm", 5));
  for (int i = 0; i < 300; ++i) {
    TickRecord k;
    k.t_s = i * 1e-3;
    k.x.desired_um = k.x.true_um = i * 1.0;
    w->appendTick(k);
  }
  ASSERT_TRUE(w->finish(RunStatus::Success).ok());
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((kDir / "interrupted.mtprun").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE run SET status = 'running', stop_utc = NULL, pid = 0", nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
}

}  // namespace

TEST(RunFixtures, DISABLED_Generate) {
  fs::create_directories(kDir);
  trajectory();
  resolution();
  displacement();
  pointToPoint();
  interrupted();
}

TEST(RunFixtures, FixturesOpenWithTheirKindAndStatus) {
  struct Expect {
    const char* file;
    const char* kind;
    RunStatus status;
    std::int64_t samples, frames;
  };
  for (const Expect& e : {Expect{"trajectory.mtprun", "trajectory", RunStatus::Success, 2201, 65},
                          Expect{"resolution.mtprun", "resolution", RunStatus::Success, 0, 100},
                          Expect{"displacement.mtprun", "displacement", RunStatus::Success, 0, 110},
                          Expect{"point_to_point.mtprun", "point_to_point", RunStatus::Success, 2400, 0},
                          Expect{"interrupted.mtprun", "trajectory", RunStatus::Interrupted, 300, 0}}) {
    auto r = RunFileReader::open(kDir / e.file);
    ASSERT_TRUE(r.ok()) << e.file << ": " << r.error().message;
    EXPECT_EQ(r->summary().kind, e.kind) << e.file;
    EXPECT_EQ(r->summary().status, e.status) << e.file;
    EXPECT_EQ(r->summary().samples, e.samples) << e.file;
    EXPECT_EQ(r->summary().frames, e.frames) << e.file;
  }
}
