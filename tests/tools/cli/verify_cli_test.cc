// handeye verify and calibrate --prior / --point_mm as a user runs them:
// simulate, calibrate, simulate again (same cell) and verify (exit 0,
// verify.yaml's keys, the page); the camera moved by 1 mm (exit 4, named);
// bad input refused with one line and exit 2; the README's worked example.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "core/camera.h"
#include "core/sim/synthetic_scene.h"
#include "core/target.h"
#include "io/formats/dataset_io.h"
#include "tests/tools/cli/cli_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;

class VerifyCliTest : public testing::CliTest {
 protected:
  VerifyCliTest() : CliTest("verify_cli") {}

  void SimulateAndCalibrate() {
    ASSERT_EQ(Run("simulate --out=" + Path("day1") + " --views=15 --seed=1")
                  .exit_code,
              0);
    const testing::RunResult c =
        Run("calibrate --dataset=" + Path("day1/dataset.yaml") + " --out=" +
            Path("cal") + " --noloo");
    ASSERT_EQ(c.exit_code, 0) << c.err;
    ASSERT_EQ(Run("simulate --out=" + Path("day2") + " --views=15 --seed=5")
                  .exit_code,
              0);
  }

  // day2 seen by a camera moved by `mm` along the flange's x (the target
  // and the robot poses as they were).
  void WriteMoved(double mm, const std::string& name) {
    Dataset d;
    std::string error;
    ASSERT_TRUE(ReadDataset(Path("day2/dataset.yaml"), &d, nullptr, &error));
    Rigid3d x = d.ground_truth->robot_side;
    x.translation.x() += mm * 1e-3;
    const std::vector<Eigen::Vector3d> points = CornersInTarget(*d.target);
    SceneRandom random(5);
    for (Sample& s : d.samples) {
      Rigid3d b;
      ASSERT_TRUE(SampleBaseFromFlange(d, s, &b));
      const Rigid3d c = (b * x).Inverse() * d.ground_truth->world_side;
      for (CornerObservation& o : s.corners) {
        ASSERT_TRUE(Project(*d.camera, c * points[o.id], &o.uv));
        o.uv += Eigen::Vector2d(random.Gaussian(0.3), random.Gaussian(0.3));
      }
    }
    ASSERT_TRUE(WriteDataset(d, Path(name), &error)) << error;
  }
};

TEST_F(VerifyCliTest, ConsistentThenMoved) {
  SimulateAndCalibrate();
  const testing::RunResult ok =
      Run("verify --result=" + Path("cal/result.yaml") + " --dataset=" +
          Path("day2/dataset.yaml") + " --out=" + Path("v") +
          " --point_mm=20,-10,500 --point_mm=0,0,400");
  ASSERT_EQ(ok.exit_code, 0) << ok.err << ok.out;
  EXPECT_THAT(ok.out, HasSubstr("verdict: consistent"));
  const YAML::Node v = YAML::LoadFile(Path("v/verify.yaml"));
  EXPECT_EQ(v["format"].as<std::string>(), "handeye-verify/1");
  EXPECT_EQ(v["verdict"].as<std::string>(), "consistent");
  EXPECT_EQ(v["result"]["sha256"].as<std::string>().size(), 64u);
  EXPECT_EQ(v["dataset"]["path"].as<std::string>(),
            Path("day2/dataset.yaml"));
  EXPECT_GE(v["p_value"].as<double>(), 1e-3);
  EXPECT_EQ(v["moved"]["name"].as<std::string>().rfind("flange_from_camera",
                                                       0) == 0 ||
                v["moved"]["name"].as<std::string>() == "base_from_target",
            true);
  EXPECT_EQ(v["views"].size(), 15u);
  EXPECT_TRUE(v["views"][0]["rms_px"].IsDefined());
  EXPECT_TRUE(v["views"][0]["p_value"].IsDefined());
  EXPECT_EQ(v["points"].size(), 2u);
  EXPECT_TRUE(std::filesystem::exists(Path("v/verify.html")));
  EXPECT_THAT(testing::ReadAll(Path("v/verify.html")),
              HasSubstr("consistent"));

  WriteMoved(1.0, "moved.yaml");
  const testing::RunResult moved =
      Run("verify --result=" + Path("cal/result.yaml") + " --dataset=" +
          Path("moved.yaml") + " --out=" + Path("m"));
  EXPECT_EQ(moved.exit_code, 4) << moved.err;
  EXPECT_THAT(moved.out, HasSubstr("verdict: MOVED"));
  const YAML::Node m = YAML::LoadFile(Path("m/verify.yaml"));
  EXPECT_EQ(m["verdict"].as<std::string>(), "moved");
  EXPECT_EQ(m["moved"]["name"].as<std::string>(), "flange_from_camera");
  EXPECT_NEAR(m["moved"]["translation_mm"].as<double>(), 1.0,
              4 * m["moved"]["translation_std_mm"].as<double>() + 0.05);
}

TEST_F(VerifyCliTest, BadInputIsOneLineAndExit2) {
  SimulateAndCalibrate();
  ASSERT_EQ(Run("simulate --out=" + Path("eth") +
                " --setup=eye_to_hand --views=8 --seed=3")
                .exit_code,
            0);
  const std::string result = " --result=" + Path("cal/result.yaml");
  for (const std::string& args :
       {"verify" + result + " --dataset=" + Path("eth/dataset.yaml") +
            " --out=" + Path("x"),
        "verify" + result + " --dataset=" + Path("day2/dataset.yaml") +
            " --out=" + Path("x") + " --point_mm=1,2",
        "verify" + result + " --dataset=" + Path("day2/dataset.yaml") +
            " --out=" + Path("x") + " --threshold=2",
        "verify --result=" + Path("day2/dataset.yaml") + " --dataset=" +
            Path("day2/dataset.yaml") + " --out=" + Path("x"),
        "calibrate --dataset=" + Path("eth/dataset.yaml") + " --out=" +
            Path("x") + " --prior=" + Path("cal/result.yaml")}) {
    const testing::RunResult r = Run(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(Path("x/verify.yaml")));
}

TEST_F(VerifyCliTest, CalibratePriorAndPoints) {
  SimulateAndCalibrate();
  ASSERT_EQ(Run("simulate --out=" + Path("few") + " --views=5 --seed=4")
                .exit_code,
            0);
  const testing::RunResult r =
      Run("calibrate --dataset=" + Path("few/dataset.yaml") + " --out=" +
          Path("upd") + " --noloo --prior=" + Path("cal/result.yaml") +
          " --point_mm=20,-10,500");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("updated from"));
  EXPECT_THAT(r.out, HasSubstr("working points"));
  const YAML::Node u = YAML::LoadFile(Path("upd/result.yaml"));
  EXPECT_EQ(u["updated_from"]["path"].as<std::string>(),
            Path("cal/result.yaml"));
  EXPECT_EQ(u["updated_from"]["sha256"].as<std::string>().size(), 64u);
  ASSERT_EQ(u["points"].size(), 1u);
  EXPECT_EQ(u["points"][0]["total_semi_axes_3sigma_mm"].size(), 3u);
  EXPECT_THAT(testing::ReadAll(Path("upd/report.html")),
              HasSubstr("Working points"));
  // The updated result reads back (report from the file alone).
  EXPECT_EQ(Run("report --result=" + Path("upd/result.yaml") + " --out=" +
                Path("r.html"))
                .exit_code,
            0);
}

// The README's "Is my calibration still good?" block, run as printed (the
// command's path put in for build/bin/handeye).
TEST_F(VerifyCliTest, ReadmeExampleRunsAsPrinted) {
  const std::string readme =
      testing::ReadAll(std::string(HANDEYE_SOURCE_DIR) + "/README.md");
  const size_t start = readme.find("\n## Is my calibration still good?\n");
  ASSERT_NE(start, std::string::npos);
  const size_t open = readme.find("```sh\n", start);
  const size_t close = readme.find("```", open + 6);
  ASSERT_LT(close, readme.find("\n## ", start + 5));
  std::string block = readme.substr(open + 6, close - open - 6);
  const std::string binary = HANDEYE_BINARY;
  for (size_t at = block.find("build/bin/handeye"); at != std::string::npos;
       at = block.find("build/bin/handeye", at + binary.size())) {
    block.replace(at, 17, binary);
  }
  const std::string script = Path("readme.sh");
  {
    std::ofstream out(script);
    out << "set -e\ncd " << dir().string() << "\n" << block;
  }
  const int status = std::system(("bash " + script + " >" +
                                  Path("readme.out") + " 2>&1").c_str());
  ASSERT_EQ(status, 0) << testing::ReadAll(Path("readme.out"));
  EXPECT_EQ(YAML::LoadFile(Path("check/verify.yaml"))["verdict"]
                .as<std::string>(),
            "consistent");
  const YAML::Node bumped = YAML::LoadFile(Path("check2/verify.yaml"));
  EXPECT_EQ(bumped["verdict"].as<std::string>(), "moved");
  EXPECT_EQ(bumped["moved"]["name"].as<std::string>(), "flange_from_camera");
  EXPECT_THAT(testing::ReadAll(Path("readme.out")), HasSubstr("exit 4"));
  EXPECT_TRUE(YAML::LoadFile(Path("cal2/result.yaml"))["updated_from"]
                  .IsDefined());
}

}  // namespace
}  // namespace handeye
