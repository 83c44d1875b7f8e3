// Report model (ReportBuilder) built from the fixture run files: the numbers of the tables.
#include <gtest/gtest.h>

#include <unistd.h>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>
#include <filesystem>
#include <optional>

#include "mtp/calib/CalibrationFactory.h"
#include "mtp/calib/CalibrationRunFile.h"
#include "mtp/calib/CalibrationRunner.h"
#include "mtp/calib/SimulatedRig.h"
#include "mtp/command/PathGenerators.h"
#include "mtp/io/RunFileReader.h"
#include "mtp/io/RunFileWriter.h"
#include "mtp/runtime/RunRecorder.h"
#include "mtp/runtime/Simulation.h"
#include "mtp/widgets/ReportBuilder.h"
#include "mtp/widgets/RunController.h"

namespace fs = std::filesystem;
using namespace mtp;

namespace {

RunFileReader fixture(const std::string& name) {
  auto r = RunFileReader::open(fs::path(MTP_SOURCE_DIR) / "tests/fixtures/runs" / name);
  EXPECT_TRUE(r.ok()) << name;
  return std::move(*r);
}

const ReportTable* findTable(const RunReport& r, const std::string& prefix) {
  for (const auto& s : r.sections) {
    for (const auto& t : s.tables) {
      if (t.title.rfind(prefix, 0) == 0) return &t;
    }
  }
  return nullptr;
}

double cell(const ReportTable& t, std::size_t row, std::size_t col) { return std::stod(t.rows.at(row).at(col)); }

/// The value column of the row of `t` whose first cell starts with `prefix` ("" when none).
std::string rowValue(const ReportTable& t, const std::string& prefix) {
  for (const auto& r : t.rows) {
    if (r.at(0).rfind(prefix, 0) == 0) return r.at(1);
  }
  return "";
}

/// A short simulated trajectory run (vision feedback, model vision) recorded to `file`.
RunSummary recordSimulatedRun(const fs::path& file, FeedbackSource feedback = FeedbackSource::Vision) {
  fs::remove(file);
  const Setup setup = defaultSetup();
  RunConfig cfg;
  cfg.path = linePath(600, 300, 1000);
  cfg.vision = VisionMode::Model;
  cfg.feedback = feedback;
  auto rec = RunRecorder::open(file, setup, cfg, "test", "0000");
  EXPECT_TRUE(rec.ok()) << rec.error().message;
  SimulationObservers obs;
  obs.tick = [&](const TickSample& t) { (*rec)->onTick(t); };
  obs.frame = [&](const FrameSample& f) { (*rec)->onFrame(f); };
  auto summary = runSimulation(setup, cfg, obs);
  EXPECT_TRUE(summary.ok());
  EXPECT_TRUE((*rec)->finish(*summary, {{"ticks", summary->ticks}}).ok());
  return *summary;
}

/// Runs the calibration `kind` on the simulated rig and records it to `file` with `conditions`.
void recordCalibration(const fs::path& file, const std::string& kind, CalibrationSettings settings,
                       const CalibrationConditions& conditions) {
  fs::remove(file);
  const Setup setup = defaultSetup();
  SimulationTruth truth;
  truth.seed = 5;
  truth.friction = kind == "friction";
  SimulatedRig sim(setup, truth);
  auto procedure = makeCalibration(kind, sim.rig(), settings);
  ASSERT_NE(procedure, nullptr);
  CalibrationRunInfo info{kind, true, "test", "0", "0000", calibrationSettingsJson(settings), conditions};
  auto f = CalibrationRunFile::open(file, info, setup);
  ASSERT_TRUE(f.ok()) << f.error().message;
  auto report = runCalibration(*procedure, std::stop_token{}, {});
  ASSERT_TRUE(report.ok()) << report.error().message;
  ASSERT_TRUE(f->record(report).ok());
}

/// The row of `t` whose first cell starts with `prefix` (nullptr when none).
const std::vector<std::string>* rowOf(const ReportTable& t, const std::string& prefix) {
  for (const auto& r : t.rows)
    if (r.at(0).rfind(prefix, 0) == 0) return &r;
  return nullptr;
}

}  // namespace

TEST(ReportBuilder, CalibrationReportGivesValuesWithUncertaintyChecksAndConditions) {
  QTemporaryDir dir;
  const fs::path file = fs::path(dir.path().toStdString()) / "friction.mtprun";
  CalibrationSettings settings;
  settings.repeats = 3;
  recordCalibration(file, "friction", settings, {"A. Operator", 21.5, "door closed"});
  auto run = RunFileReader::open(file);
  ASSERT_TRUE(run.ok());
  auto rep = buildRunReport(*run);
  ASSERT_TRUE(rep.ok()) << rep.error().message;
  EXPECT_EQ(rep->title, "Calibration report");
  const ReportTable* values = findTable(*rep, "Values with uncertainty");
  ASSERT_NE(values, nullptr);
  ASSERT_EQ(values->columns.at(2), "u");
  ASSERT_EQ(values->columns.at(3), "U (k = 2)");
  // Friction ramps are independent repeats: u = s/√3 and U = 2u, or undetermined when the three
  // ramps gave the same voltage (below the ramp's resolution) — never a u of 0.
  int stated = 0;
  for (const auto& r : values->rows) {
    if (r.at(0).rfind("breakaway voltage", 0) != 0) continue;
    if (r.at(2) == "-") {
      EXPECT_NE(r.at(6).find("below the resolution"), std::string::npos) << r.at(0) << ": " << r.at(6);
      continue;
    }
    ++stated;
    const double u = std::stod(r.at(2)), bigU = std::stod(r.at(3));
    EXPECT_GT(u, 0);
    EXPECT_NEAR(bigU, 2 * u, 0.06 * bigU) << "both rounded to two significant digits";
    EXPECT_NE(r.at(6).find("type A"), std::string::npos);
  }
  EXPECT_GT(stated, 0) << "some direction's ramps differ";
  const ReportTable* checks = findTable(*rep, "Checks against stated tolerances");
  ASSERT_NE(checks, nullptr);
  ASSERT_EQ(checks->rows.size(), 3u);
  for (const auto& r : checks->rows) {
    EXPECT_TRUE(r.at(4) == "pass" || r.at(4) == "FAIL") << r.at(0) << ": " << r.at(4);
    EXPECT_EQ(r.at(5), "default");
  }
  const ReportTable* cond = findTable(*rep, "Conditions of the measurement");
  ASSERT_NE(cond, nullptr);
  EXPECT_EQ(rowValue(*cond, "Operator"), "A. Operator");
  EXPECT_EQ(rowValue(*cond, "Ambient temperature"), "21.5");
  EXPECT_EQ(rowValue(*cond, "Notes"), "door closed");

  // Entered at export: replaces the run file's field, keeps the others.
  ReportOptions options;
  options.conditions.operatorName = "B. Reviewer";
  auto again = buildRunReport(*run, options);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(rowValue(*findTable(*again, "Conditions of the measurement"), "Operator"), "B. Reviewer");
  EXPECT_EQ(rowValue(*findTable(*again, "Conditions of the measurement"), "Notes"), "door closed");
}

TEST(ReportBuilder, MagnificationReportStatesTheStandardErrorBesideTheFrameSpread) {
  QTemporaryDir dir;
  const fs::path file = fs::path(dir.path().toStdString()) / "magnification.mtprun";
  CalibrationSettings settings;
  settings.frames = 8;
  settings.crossCheck = false;
  recordCalibration(file, "magnification", settings, {});
  auto run = RunFileReader::open(file);
  ASSERT_TRUE(run.ok());
  auto rep = buildRunReport(*run);
  ASSERT_TRUE(rep.ok()) << rep.error().message;
  const ReportTable* values = findTable(*rep, "Values with uncertainty");
  ASSERT_NE(values, nullptr);
  const auto* m = rowOf(*values, "M⁻¹");
  ASSERT_NE(m, nullptr);
  // The procedure states the standard error of the mean (u) and the frames' spread apart.
  const double u = std::stod(m->at(2));
  EXPECT_GT(u, 0.0);
  EXPECT_LT(u, 0.01);
  EXPECT_NE(m->at(5).find("per-frame σ, N = 8 frames"), std::string::npos) << m->at(5);
  EXPECT_NE(m->at(6).find("stated by the procedure (inv_magnification_u)"), std::string::npos) << m->at(6);
  const ReportTable* checks = findTable(*rep, "Checks against stated tolerances");
  ASSERT_NE(checks, nullptr);
  const auto* expanded = rowOf(*checks, "expanded uncertainty of M⁻¹");
  ASSERT_NE(expanded, nullptr);
  EXPECT_NE(expanded->at(4), "not evaluated");
  EXPECT_EQ(rowValue(*findTable(*rep, "Conditions of the measurement"), "Operator"), "- (not entered)");
}

TEST(ReportBuilder, RecordsGainsPathAndEstimatorSettings) {
  QTemporaryDir dir;
  const fs::path file = fs::path(dir.path().toStdString()) / "run.mtprun";
  recordSimulatedRun(file);
  auto run = RunFileReader::open(file);
  ASSERT_TRUE(run.ok());
  auto rep = buildRunReport(*run);
  ASSERT_TRUE(rep.ok()) << rep.error().message;
  const ReportTable* gains = findTable(*rep, "Controller gains at the start of the run");
  const ReportTable* path = findTable(*rep, "Path parameters");
  const ReportTable* est = findTable(*rep, "Estimator and vision settings");
  ASSERT_NE(gains, nullptr);
  ASSERT_NE(path, nullptr);
  ASSERT_NE(est, nullptr);
  EXPECT_FALSE(rowValue(*gains, "x.kp").empty());
  EXPECT_FALSE(rowValue(*path, "length_um").empty());
  EXPECT_EQ(rowValue(*est, "vision"), "model");
}

TEST(ReportBuilder, EventListIsReadableAndSaysWhenItIsCut) {
  QTemporaryDir dir;
  const fs::path file = fs::path(dir.path().toStdString()) / "events.mtprun";
  RunProvenance p;
  p.kind = "other";
  auto w = RunFileWriter::open(file, p);
  ASSERT_TRUE(w.ok()) << w.error().message;
  for (int i = 0; i < 45; ++i) (*w)->appendEvent(0.1 * i, "gains", R"({"axis": "x", "kp": {"old": 0.08, "new": 0.1}})");
  ASSERT_TRUE((*w)->finish(RunStatus::Success).ok());
  auto run = RunFileReader::open(file);
  ASSERT_TRUE(run.ok());
  auto rep = buildRunReport(*run);
  ASSERT_TRUE(rep.ok());
  const ReportTable* ev = findTable(*rep, "Events");
  ASSERT_NE(ev, nullptr);
  EXPECT_EQ(ev->rows.size(), 40u);
  EXPECT_EQ(ev->rows[0].at(2), "axis = x; kp.new = 0.1; kp.old = 0.08") << "not raw JSON";
  bool note = false;
  for (const auto& s : rep->sections)
    for (const auto& para : s.paragraphs) note = note || para.find("Showing the first 40 of 45 events") == 0;
  EXPECT_TRUE(note) << "the cut is said";
}

TEST(ReportBuilder, ResolutionTableGivesSixSigmaOfTheFrames) {
  auto run = fixture("resolution.mtprun");
  auto rep = buildRunReport(run);
  ASSERT_TRUE(rep.ok()) << rep.error().message;
  const ReportTable* t = findTable(*rep, "Experimental resolution");
  ASSERT_NE(t, nullptr);
  ASSERT_EQ(t->rows.size(), 3u);
  // Fixture drawn with 6σ = 0.93 µm, 2.16 µm, 0.001368 rad (Table 4.5); 100 samples → ±15 %.
  EXPECT_NEAR(cell(*t, 0, 4), 0.93, 0.15);
  EXPECT_NEAR(cell(*t, 1, 4), 2.16, 0.35);
  EXPECT_NEAR(cell(*t, 2, 4), 0.001368, 0.0002);
  EXPECT_GT(cell(*t, 0, 7), 0.98) << "normal probability plot r of Gaussian data";
  // 3 normal probability plots + 3 distributions with LSL/USL markers.
  std::size_t withLimits = 0, plots = 0;
  for (const auto& s : rep->sections) {
    for (const auto& p : s.plots) {
      ++plots;
      withLimits += p.vlines.size() == 3;
    }
  }
  EXPECT_EQ(plots, 6u);
  EXPECT_EQ(withLimits, 3u);
}

TEST(ReportBuilder, DisplacementRegressionRecoversTheSlope) {
  auto run = fixture("displacement.mtprun");
  auto rep = buildRunReport(run);
  ASSERT_TRUE(rep.ok());
  const ReportTable* steps = findTable(*rep, "X-coordinates");
  ASSERT_NE(steps, nullptr);
  EXPECT_EQ(steps->rows.size(), 11u);
  EXPECT_DOUBLE_EQ(cell(*steps, 10, 1), 10.0) << "known displacement in LCD px";
  const ReportTable* reg = findTable(*rep, "Regression");
  ASSERT_NE(reg, nullptr);
  EXPECT_NEAR(cell(*reg, 0, 1), 0.99439, 2e-4);
  EXPECT_GT(cell(*reg, 2, 1), 0.99999);
}

TEST(ReportBuilder, PointToPointGivesReversalAndRepeatabilityPerAxis) {
  auto run = fixture("point_to_point.mtprun");
  auto rep = buildRunReport(run);
  ASSERT_TRUE(rep.ok());
  const ReportTable* axes = findTable(*rep, "Axis results");
  ASSERT_NE(axes, nullptr);
  ASSERT_EQ(axes->rows.size(), 2u);
  EXPECT_EQ(axes->rows[0][1], "5") << "five targets";
  EXPECT_EQ(axes->rows[0][2], "20") << "5 targets × 2 directions × 2 cycles";
  // Fixture: reversal offset ±0.9 µm on X, ±0.6 µm on Y, noise σ = 0.4 µm.
  EXPECT_NEAR(cell(*axes, 0, 10), 1.8, 0.8);
  EXPECT_NEAR(cell(*axes, 1, 10), 1.2, 0.8);
  EXPECT_GT(cell(*axes, 0, 3), cell(*axes, 0, 9)) << "accuracy A includes the reversal";
}

TEST(ReportBuilder, TrajectoryMarksTheLargestDeviation) {
  auto run = fixture("trajectory.mtprun");
  auto rep = buildRunReport(run);
  ASSERT_TRUE(rep.ok());
  const ReportTable* worst = findTable(*rep, "Largest deviations");
  ASSERT_NE(worst, nullptr);
  ASSERT_EQ(worst->rows.size(), 3u);
  // Fixture carries a 35 µm X bump around t = 1.6 s, across the last side (X = 0).
  EXPECT_NEAR(cell(*worst, 0, 1), 1.6, 0.06);
  EXPECT_GT(cell(*worst, 0, 4), 25.0);
  EXPECT_LT(cell(*worst, 0, 4), 45.0);
  const ReportTable* stats = findTable(*rep, "Deviation statistics");
  ASSERT_NE(stats, nullptr);
  EXPECT_EQ(stats->rows[0][2], "µm");
  const ReportTable* ctrl = findTable(*rep, "Controller settings");
  ASSERT_NE(ctrl, nullptr);
  EXPECT_EQ(ctrl->rows[0][0].rfind("controller.", 0), 0u);
  ASSERT_FALSE(rep->sections[1].plots.empty());
  EXPECT_EQ(rep->sections[1].plots[0].marks.size(), 3u);
  EXPECT_NE(rep->subtitle.find("square-2mm"), std::string::npos);
  EXPECT_NE(rep->subtitle.find("hybrid"), std::string::npos);
}

TEST(ReportBuilder, TrajectoryPredictorErrorIsTheLoopsOwn) {
  const fs::path file = fs::temp_directory_path() / ("mtp_report_pe_" + std::to_string(::getpid()) + ".mtprun");
  const RunSummary summary = recordSimulatedRun(file);
  ASSERT_GT(summary.predictorErrorRmsUm, 0.0);
  ASSERT_LT(summary.predictorErrorRmsUm, 50.0) << "ē is µm-sized, not the position";
  auto run = RunFileReader::open(file);
  ASSERT_TRUE(run.ok()) << run.error().message;
  auto ticks = run->ticks();
  ASSERT_TRUE(ticks.ok());
  // The figure the report states: the recorded per-tick ē, RMS'd as the run statistics do.
  const double reported = predictorErrorRmsUm(*ticks);
  EXPECT_NEAR(reported, summary.predictorErrorRmsUm, 1e-6 * summary.predictorErrorRmsUm);
  auto rep = buildRunReport(*run);
  ASSERT_TRUE(rep.ok()) << rep.error().message;
  const ReportTable* stats = findTable(*rep, "Deviation statistics");
  ASSERT_NE(stats, nullptr);
  const std::string pe = rowValue(*stats, "predictor error ē, RMS");
  ASSERT_FALSE(pe.empty());
  EXPECT_NEAR(std::stod(pe), summary.predictorErrorRmsUm, 5e-4 + 1e-6 * summary.predictorErrorRmsUm) << pe;
  // The plotted ē is the recorded one, point for point (thinned plots keep their samples).
  const ReportPlot* plot = nullptr;
  for (const auto& sec : rep->sections)
    for (const auto& p : sec.plots)
      if (p.title.rfind("Predictor error", 0) == 0) plot = &p;
  ASSERT_NE(plot, nullptr);
  ASSERT_EQ(plot->series.size(), 2u);
  double maxPlotted = 0, maxRecorded = 0;
  for (double v : plot->series[0].y) maxPlotted = std::max(maxPlotted, std::abs(v));
  for (const auto& t : *ticks) maxRecorded = std::max(maxRecorded, std::abs(t.x.predictor_error_um));
  EXPECT_LE(maxPlotted, maxRecorded + 1e-12);
  EXPECT_GT(maxPlotted, 0.0);
  fs::remove(file);
}

TEST(ReportBuilder, EncoderFeedbackRunSaysThePredictorErrorIsNotRecorded) {
  const fs::path file = fs::temp_directory_path() / ("mtp_report_enc_" + std::to_string(::getpid()) + ".mtprun");
  (void)recordSimulatedRun(file, FeedbackSource::Encoder);
  auto run = RunFileReader::open(file);
  ASSERT_TRUE(run.ok());
  auto rep = buildRunReport(*run);
  ASSERT_TRUE(rep.ok());
  const ReportTable* stats = findTable(*rep, "Deviation statistics");
  ASSERT_NE(stats, nullptr);
  EXPECT_EQ(rowValue(*stats, "predictor error ē, RMS"), "not recorded");
  fs::remove(file);
}

TEST(ReportBuilder, GuiRunSummaryAndReportStateTheSameDeviation) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  RunController controller(defaultSetup());
  controller.setRunDirectory(dir.path());
  std::optional<RunSummary> gui;
  QObject::connect(&controller, &RunController::runEnded, [&](const RunSummary& s) { gui = s; });
  RunConfig cfg;
  cfg.path = linePath(400, 200, 1000);
  cfg.vision = VisionMode::Model;
  ASSERT_TRUE(controller.start(cfg).ok());
  ASSERT_TRUE(QTest::qWaitFor([&] { return gui.has_value(); }, 60000));
  ASSERT_GT(gui->maxDevUm, 0.0);
  auto run = RunFileReader::open(controller.lastRunFile().toStdString());
  ASSERT_TRUE(run.ok()) << run.error().message;
  auto rep = buildRunReport(*run);
  ASSERT_TRUE(rep.ok()) << rep.error().message;
  const ReportTable* stats = findTable(*rep, "Deviation statistics");
  ASSERT_NE(stats, nullptr);
  // The figures the status bar shows (MainWindow::onRunEnded, 2 decimals), from the one RunSummary.
  const std::string maxRow = rowValue(*stats, "path deviation, max (run statistics)");
  const std::string rmsRow = rowValue(*stats, "path deviation, RMS (run statistics)");
  ASSERT_FALSE(maxRow.empty());
  ASSERT_FALSE(rmsRow.empty());
  EXPECT_NEAR(std::stod(maxRow), gui->maxDevUm, 0.005 + 1e-9);
  EXPECT_NEAR(std::stod(rmsRow), gui->rmsDevUm, 0.005 + 1e-9);
  auto ticks = run->ticks();
  ASSERT_TRUE(ticks.ok());
  EXPECT_NEAR(predictorErrorRmsUm(*ticks), gui->predictorErrorRmsUm, 1e-6 * gui->predictorErrorRmsUm + 1e-12);
}
