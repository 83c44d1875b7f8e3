// `mtp render`: frame + ground truth; a POSE.json built from a data-set truth file's "params"
// reproduces that truth exactly; bad input gets a clear error.
#include <gtest/gtest.h>

#include <unistd.h>
#include "CliRun.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

using cli_test::Output;
using cli_test::runMtp;

namespace {

fs::path tempDir() {
  const fs::path d = fs::temp_directory_path() / ("mtp-render-test-" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

void writeJson(const fs::path& p, const nlohmann::json& j) { std::ofstream(p) << j.dump(); }

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(RenderCommand, ReproducesTheDataSetGroundTruthFromItsParams) {
  const fs::path data = fs::path(MTP_SHARED_DIR) / "data" / "estimation";
  const fs::path dir = tempDir();
  for (const char* name : {"crosshair/crosshair_000", "crosshair/crosshair_017", "crosshair/crosshair_031",
                           "checker/checker_004", "series/x03_00", "series/y07_02"}) {
    SCOPED_TRACE(name);
    const fs::path truthFile = data / (std::string(name) + ".json");
    const nlohmann::json truth = readJson(truthFile);
    const fs::path pose = dir / "pose.json", out = dir / "frame.png";
    writeJson(pose, truth["params"]);
    fs::remove(out);
    const Output o = runMtp("render --setup " + (truthFile.parent_path() / "setup.json").string() + " --pose " +
                            pose.string() + " --out " + out.string());
    ASSERT_EQ(o.status, 0) << o.out;
    ASSERT_TRUE(fs::exists(out));
    EXPECT_GT(fs::file_size(out), 1000u);
    const nlohmann::json mine = readJson(dir / "frame.json");
    EXPECT_NEAR(mine["x_px"].get<double>(), truth["x_px"].get<double>(), 1e-9);
    EXPECT_NEAR(mine["y_px"].get<double>(), truth["y_px"].get<double>(), 1e-9);
    EXPECT_NEAR(mine["theta_rad"].get<double>(), truth["theta_rad"].get<double>(), 1e-9);
    EXPECT_NEAR(mine["camera_T_um"][0].get<double>(), truth["camera_T_um"][0].get<double>(), 1e-6);
    EXPECT_NEAR(mine["camera_T_um"][1].get<double>(), truth["camera_T_um"][1].get<double>(), 1e-6);
    EXPECT_EQ(mine["pattern"], truth["pattern"]);
    EXPECT_DOUBLE_EQ(mine["lcd_um_per_ccd_px"].get<double>(), truth["lcd_um_per_ccd_px"].get<double>());
  }
}

TEST(RenderCommand, DefaultSetupMinimalPoseAndSameSeedSameFrame) {
  const fs::path dir = tempDir();
  writeJson(dir / "p.json", {{"pattern", "crosshair"},
                             {"stripe_index", 1920},
                             {"row_index", 512},
                             {"theta_rad", 0.25},
                             {"offset_u_px", 10.5},
                             {"offset_v_px", -3.0},
                             {"seed", 9},
                             {"code_offset_x_um", 30.0},
                             {"code_offset_y_um", 99.0}});
  ASSERT_EQ(runMtp("render --pose " + (dir / "p.json").string() + " --out " + (dir / "a.png").string()).status, 0);
  ASSERT_EQ(runMtp("render --pose " + (dir / "p.json").string() + " --out " + (dir / "b.png").string()).status, 0);
  const nlohmann::json t = readJson(dir / "a.json");
  EXPECT_NEAR(t["x_px"].get<double>(), 319.5 + 10.5, 1e-9);
  EXPECT_NEAR(t["y_px"].get<double>(), 239.5 - 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(t["theta_rad"].get<double>(), 0.25);
  EXPECT_EQ(t["code"]["x_code"], 10);
  EXPECT_EQ(t["code"]["y_code"], 33);
  std::ifstream a(dir / "a.png", std::ios::binary), b(dir / "b.png", std::ios::binary);
  const std::string sa((std::istreambuf_iterator<char>(a)), {}), sb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(sa, sb);
}

TEST(RenderCommand, BadInputGetsAClearErrorNamingTheKey) {
  const fs::path dir = tempDir();
  const std::string out = " --out " + (dir / "x.png").string();
  writeJson(dir / "nostripe.json", {{"row_index", 3}});
  Output o = runMtp("render --pose " + (dir / "nostripe.json").string() + out);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.out.find("stripe_index"), std::string::npos) << o.out;

  writeJson(dir / "pattern.json", {{"stripe_index", 3}, {"row_index", 3}, {"pattern", "circle"}});
  o = runMtp("render --pose " + (dir / "pattern.json").string() + out);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.out.find("pattern"), std::string::npos) << o.out;

  writeJson(dir / "outside.json", {{"stripe_index", 99999}, {"row_index", 3}});
  o = runMtp("render --pose " + (dir / "outside.json").string() + out);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.out.find("outside"), std::string::npos) << o.out;

  writeJson(dir / "weights.json", {{"stripe_index", 3}, {"row_index", 3}, {"stripe_weights", {1, 2}}});
  o = runMtp("render --pose " + (dir / "weights.json").string() + out);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.out.find("stripe_weights"), std::string::npos) << o.out;

  std::ofstream(dir / "broken.json") << "{\"stripe_index\": ";
  o = runMtp("render --pose " + (dir / "broken.json").string() + out);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.out.find("not valid JSON"), std::string::npos) << o.out;

  writeJson(dir / "ok.json", {{"stripe_index", 1920}, {"row_index", 512}});
  o = runMtp("render --pose " + (dir / "ok.json").string() + " --out " + (dir / "no-such-dir" / "x.png").string());
  EXPECT_EQ(o.status, 1);
  EXPECT_NE(o.out.find("cannot write"), std::string::npos) << o.out;

  // FRAME.json beside FRAME.png must never overwrite the pose file.
  o = runMtp("render --pose " + (dir / "ok.json").string() + " --out " + (dir / "ok.png").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.out.find("overwrite"), std::string::npos) << o.out;
  EXPECT_EQ(readJson(dir / "ok.json")["stripe_index"], 1920);
  o = runMtp("render --pose " + (dir / "ok.json").string() + " --out " + (dir / "x.txt").string());
  EXPECT_EQ(o.status, 2);

  o = runMtp("render --help");
  EXPECT_EQ(o.status, 0);
  EXPECT_NE(o.out.find("psf_sigma_px"), std::string::npos);
}
