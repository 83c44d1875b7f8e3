// Report model (ReportBuilder) built from the fixture run files: the numbers of the tables.
#include <gtest/gtest.h>

#include <filesystem>

#include "mtp/widgets/ReportBuilder.h"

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

}  // namespace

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
