// `mtp iso230`: the ISO 230-2 bidirectional positioning test on the simulated bench. The vision
// measurement is checked against the simulation's truth; the report draws the error chart.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "CliRun.h"

using cli_test::Output;

namespace {

Output runMtp(const std::string& args) { return cli_test::runMtp(args, "2>/dev/null"); }

double value(const nlohmann::json& r, const char* q) { return r.at(q).at("value_um").get<double>(); }
double expanded(const nlohmann::json& r, const char* q) { return r.at(q).at("U_um").get<double>(); }

}  // namespace

TEST(Iso230Command, VisionMeasuresTheStagesGeometricErrorsAsTheTruthHasThem) {
  // Encoder feedback: the leadscrew's geometric errors stay in the positions; the vision sensor,
  // looking at the LCD on the stage, measures them as an interferometer would.
  const Output o = runMtp(
      "iso230 --axis x --targets 0,1000,2000,3000 --repeats 3 --dwell-s 0.6 "
      "--feedback encoder --geometric-errors on");
  ASSERT_EQ(o.status, 0) << o.out;
  ASSERT_TRUE(o.last.at("ok").get<bool>()) << o.out;
  EXPECT_EQ(o.last.at("stops").get<int>(), 3 * (2 * 4 + 2));
  const nlohmann::json& v = o.last.at("vision");
  const nlohmann::json& t = o.last.at("truth");
  EXPECT_GT(value(v, "E"), 5.0) << "the geometric errors are seen";
  for (const char* q : {"A", "E", "M", "B", "E_up", "E_down"}) {
    const double u = std::hypot(expanded(v, q), expanded(t, q));
    EXPECT_NEAR(value(v, q), value(t, q), std::max(u, 0.05)) << q;
  }
  ASSERT_EQ(v.at("per_target").size(), 4u);
  EXPECT_EQ(v.at("k").get<double>(), 2.0);
}

TEST(Iso230Command, VisionFeedbackCorrectsTheGeometricErrors) {
  const std::string args = "iso230 --axis y --targets 0,1500,3000 --repeats 2 --dwell-s 0.6 --geometric-errors on";
  const Output closed = runMtp(args);
  const Output open = runMtp(args + " --feedback encoder");
  ASSERT_EQ(closed.status, 0) << closed.out;
  ASSERT_EQ(open.status, 0) << open.out;
  EXPECT_LT(value(closed.last.at("truth"), "A"), 0.2 * value(open.last.at("truth"), "A"))
      << "MTP closes the loop through the target on the stage (chapter 6)";
}

TEST(Iso230Command, RecordsARunWhoseReportHasTheQuantitiesAndTheChart) {
  const auto dir = std::filesystem::temp_directory_path() / ("mtp-iso230-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string run = (dir / "iso.mtprun").string(), html = (dir / "iso.html").string();
  const Output o = runMtp("iso230 --targets 0,500,1000 --repeats 2 --dwell-s 0.5 --scale-u-rel 1e-4 --out " + run);
  ASSERT_EQ(o.status, 0) << o.out;
  EXPECT_EQ(o.last.at("run_file"), run);
  EXPECT_EQ(runMtp("iso230 --targets 0,500 --repeats 2 --out " + run).status, 2) << "never over an existing file";
  const Output r = runMtp("report " + run + " --out " + html);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.last.at("kind"), "iso230_2");
  std::ifstream in(html);
  std::stringstream s;
  s << in.rdbuf();
  const std::string page = s.str();
  EXPECT_NE(page.find("ISO 230-2 bidirectional positioning test, axis X"), std::string::npos);
  EXPECT_NE(page.find("mean reversal value"), std::string::npos);
  EXPECT_NE(page.find("U (k = 2) [µm]"), std::string::npos);
  EXPECT_NE(page.find("data:image/png;base64,"), std::string::npos) << "the error-versus-position chart";
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}

TEST(Iso230Command, RefusesATestTheStandardCannotEvaluate) {
  EXPECT_EQ(runMtp("iso230 --targets 0 --repeats 5").status, 2) << "one target";
  EXPECT_EQ(runMtp("iso230 --targets 0,100 --repeats 1").status, 2) << "one approach per direction";
  EXPECT_EQ(runMtp("iso230 --targets 0,0 --repeats 2").status, 2) << "a target twice";
  EXPECT_EQ(runMtp("iso230 --targets 0,100 --out x.csv").status, 2) << "--out is a run file";
  EXPECT_EQ(runMtp("iso230 --targets 0,1e9 --repeats 2").status, 2) << "beyond the stage's travel";
}
