// Golden closed-loop traces: a refactor that changes what the loop does shows up as a diff.
// Every 10 ms: desired, feedback, volts and ē (eq. 6.16–6.18) of two deterministic runs (model
// vision on the virtual clock): the hysteresis path (hybrid protocol) and a line (digital code).
// Regenerate after an intended change with MTP_REGENERATE_GOLDEN=1 (the test then writes the files
// under tests/fixtures/golden/ and fails, so that a regeneration is never silent), and say why in
// the commit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "mtp/command/PathGenerators.h"
#include "mtp/runtime/Simulation.h"

namespace mtp {
namespace {

namespace fs = std::filesystem;
const fs::path kDir = fs::path(MTP_SOURCE_DIR) / "tests/fixtures/golden";
constexpr int kColumns = 9;  // t_s, desired x/y, feedback x/y, volts x/y, ē x/y

std::vector<std::array<double, kColumns>> trace(const RunConfig& c) {
  std::vector<std::array<double, kColumns>> rows;
  std::uint64_t k = 0;
  SimulationObservers obs;
  obs.tick = [&](const TickSample& s) {
    if (k++ % 10 != 0) return;
    rows.push_back({static_cast<double>(s.tNs) * 1e-9, s.desired.x, s.desired.y, s.feedback.x, s.feedback.y,
                    s.voltage[0], s.voltage[1], s.predictorErrorUm[0], s.predictorErrorUm[1]});
  };
  auto r = runSimulation(defaultSetup(), c, obs);
  EXPECT_TRUE(r.ok()) << r.error().message;
  return rows;
}

void compareWithGolden(const std::string& name, const RunConfig& c) {
  const auto rows = trace(c);
  ASSERT_GT(rows.size(), 100u);
  const fs::path file = kDir / (name + ".csv");
  if (std::getenv("MTP_REGENERATE_GOLDEN")) {
    fs::create_directories(kDir);
    std::ofstream out(file);
    out << "t_s,desired_x_um,desired_y_um,feedback_x_um,feedback_y_um,volt_x,volt_y,pe_x_um,pe_y_um\n";
    out << std::setprecision(12);
    for (const auto& r : rows) {
      for (int i = 0; i < kColumns; ++i) out << (i ? "," : "") << r[static_cast<std::size_t>(i)];
      out << '\n';
    }
    ASSERT_TRUE(out.good()) << "cannot write " << file;
    FAIL() << "regenerated " << file << " (unset MTP_REGENERATE_GOLDEN to compare)";
  }
  std::ifstream in(file);
  ASSERT_TRUE(in) << "missing golden trace " << file << " (run with MTP_REGENERATE_GOLDEN=1)";
  std::string line;
  std::getline(in, line);  // header
  std::size_t n = 0;
  int reported = 0;
  while (std::getline(in, line) && n < rows.size()) {
    std::stringstream ss(line);
    std::string cell;
    for (int i = 0; i < kColumns && std::getline(ss, cell, ','); ++i) {
      const double want = std::stod(cell), got = rows[n][static_cast<std::size_t>(i)];
      // 12 significant digits in the file; the loop itself is deterministic.
      if (std::abs(got - want) > 1e-9 * std::max(1.0, std::abs(want)) && reported++ < 5)
        ADD_FAILURE() << name << " row " << n << " column " << i << ": " << got << " vs golden " << want;
    }
    ++n;
  }
  EXPECT_EQ(n, rows.size()) << name << ": the run's length changed";
}

TEST(GoldenTrace, HysteresisHybridModelVision) {
  RunConfig c;
  c.path = hysteresisPath();
  c.vision = VisionMode::Model;
  compareWithGolden("hysteresis-hybrid-model", c);
}

TEST(GoldenTrace, LineDigitalCodeModelVision) {
  RunConfig c;
  c.path = linePath(1500, 800, 1000);
  c.protocol = CommandProtocol::DigitalCode;
  c.vision = VisionMode::Model;
  compareWithGolden("line-digital-code-model", c);
}

}  // namespace
}  // namespace mtp
