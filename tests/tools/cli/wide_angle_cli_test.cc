// `simulate --camera_model --fov_deg` and `calibrate --intrinsics=FILE` as a
// user runs them: a 190 deg Kannala-Brandt scene, calibrated as simulated
// and with the same camera from a ROS camera_info file (the same numbers in
// result.yaml), and the refusals of each flag.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/formats/dataset_io.h"
#include "tests/tools/cli/cli_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using testing::ReadAll;
using testing::RunResult;

class WideAngleCli : public testing::CliTest {
 protected:
  WideAngleCli() : CliTest("wide") {}
};

std::string G(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.17g", v);
  return buffer;
}

// The flange_from_camera block of result.yaml's `refined:` section.
std::string RefinedBlock(const std::string& result) {
  const size_t at = result.find("\nrefined:");
  if (at == std::string::npos) return "";
  const size_t end = result.find("\nuncertainty:", at);
  return result.substr(at, end - at);
}

TEST_F(WideAngleCli, SimulateFisheyeAndCalibrateFromACameraInfoFile) {
  RunResult r = Run("simulate --camera_model=kannala_brandt --fov_deg=190 "
                    "--views=15 --seed=4 --out=" + Path("sim"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Dataset dataset;
  std::vector<std::string> warnings;
  std::string error;
  ASSERT_TRUE(ReadDataset(Path("sim/dataset.yaml"), &dataset, &warnings,
                          &error))
      << error;
  ASSERT_TRUE(dataset.camera.has_value());
  const CameraModel& c = *dataset.camera;
  ASSERT_EQ(c.model, CameraModelType::kKannalaBrandt);
  ASSERT_EQ(c.distortion.size(), 4u);
  r = Run("calibrate --dataset=" + Path("sim/dataset.yaml") +
          " --noloo --out=" + Path("own"));
  ASSERT_EQ(r.exit_code, 0) << r.err;

  std::ofstream(Path("info.yaml"))
      << "image_width: " << c.width << "\nimage_height: " << c.height
      << "\ncamera_matrix: {rows: 3, cols: 3, data: [" << G(c.fx) << ", 0, "
      << G(c.cx) << ", 0, " << G(c.fy) << ", " << G(c.cy)
      << ", 0, 0, 1]}\ndistortion_model: equidistant\n"
         "distortion_coefficients: {rows: 1, cols: 4, data: ["
      << G(c.distortion[0]) << ", " << G(c.distortion[1]) << ", "
      << G(c.distortion[2]) << ", " << G(c.distortion[3]) << "]}\n";
  r = Run("calibrate --dataset=" + Path("sim/dataset.yaml") +
          " --intrinsics=" + Path("info.yaml") + " --noloo --out=" +
          Path("file"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("ROS camera_info"));
  const std::string own = RefinedBlock(ReadAll(Path("own/result.yaml")));
  ASSERT_FALSE(own.empty());
  EXPECT_EQ(own, RefinedBlock(ReadAll(Path("file/result.yaml"))));
}

TEST_F(WideAngleCli, RefusalsNameTheFlag) {
  RunResult r = Run("simulate --camera_model=fisheye --out=" + Path("a"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--camera_model"));
  r = Run("simulate --camera_model=pinhole --fov_deg=190 --out=" + Path("b"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--fov_deg"));
  r = Run("simulate --out=" + Path("sim") + " --views=6");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ofstream(Path("bad.yaml")) << "camera_matrix: [1, 2, 3]\n";
  r = Run("calibrate --dataset=" + Path("sim/dataset.yaml") +
          " --intrinsics=" + Path("bad.yaml") + " --out=" + Path("c"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("bad.yaml"));
  EXPECT_THAT(r.err, HasSubstr("camera_matrix"));
  EXPECT_FALSE(std::filesystem::exists(Path("c/result.yaml")));
}

}  // namespace
}  // namespace handeye
