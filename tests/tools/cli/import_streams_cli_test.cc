// `handeye import --from=streams` then `handeye calibrate`, run as a user
// runs them, on simulated streams (tests/io/import/stream_test_util.h): the
// printed offset, the calibrated flange_from_camera against the
// simulation's truth, the offset in the report; exit code 2 for streams
// that do not overlap, unsorted stamps and missing flags; the CSV
// importer's message for a folder of several CSVs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "core/rotation.h"
#include "io/formats/result_io.h"
#include "tests/io/import/stream_test_util.h"
#include "tests/tools/cli/cli_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using stream_test::StreamScene;

// The offset in ms printed after `marker`, NaN when absent.
double OffsetMsAfter(const std::string& text, const std::string& marker) {
  const size_t at = text.find(marker);
  if (at == std::string::npos) return std::nan("");
  return std::atof(text.c_str() + at + marker.size());
}

class ImportStreamsCliTest : public testing::CliTest {
 protected:
  ImportStreamsCliTest() : CliTest("import_streams") {}

  void Write(const std::string& name, const std::string& text) {
    std::ofstream(Path(name)) << text;
  }
  std::string StreamFlags() const {
    return "import --from=streams --robot=" + Path("robot.csv") +
           " --camera=" + Path("camera.csv");
  }
};

TEST_F(ImportStreamsCliTest, ImportThenCalibrate) {
  const StreamScene scene = stream_test::DefaultScene(0.037);
  Write("robot.csv", stream_test::RobotCsv(scene));
  Write("camera.csv", stream_test::CameraCsv(scene));
  const testing::RunResult import = Run(
      StreamFlags() + " --setup=eye_in_hand --max_samples=60 --out=" +
      Path("imported"));
  ASSERT_EQ(import.exit_code, 0) << import.err << import.out;
  EXPECT_NEAR(OffsetMsAfter(import.out, "\ntime offset: "), 37.0, 3.0)
      << import.out;
  // Every choice echoed once: the setup (given) and the unit.
  EXPECT_THAT(import.out, HasSubstr("note: setup: eye_in_hand (given)\n"));
  EXPECT_EQ(import.out.find("setup"), import.out.rfind("setup"))
      << import.out;
  EXPECT_THAT(import.out,
              HasSubstr("stream translations in metres (assumed; override "
                        "with --metres_per_unit)"));
  const testing::RunResult calibrate =
      Run("calibrate --dataset=" + Path("imported/dataset.yaml") +
          " --out=" + Path("calibrated") + " --noloo");
  ASSERT_EQ(calibrate.exit_code, 0) << calibrate.err << calibrate.out;
  EXPECT_NEAR(OffsetMsAfter(calibrate.out, "robot time t + offset): "), 37.0,
              3.0)
      << calibrate.out;
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(
      ReadResult(Path("calibrated/result.yaml"), &result, nullptr, &error))
      << error;
  const Rigid3d& x = result.RobotSide();
  EXPECT_LT(RotationAngle(Eigen::Quaterniond(
                x.rotation.conjugate() * scene.flange_from_camera.rotation)),
            0.1 * M_PI / 180.0);
  EXPECT_LT((x.translation - scene.flange_from_camera.translation).norm(),
            1e-3);
  EXPECT_NEAR(OffsetMsAfter(testing::ReadAll(Path("calibrated/report.html")),
                            "streams paired at camera time + "),
              37.0, 3.0);
}

TEST_F(ImportStreamsCliTest, RefusalsExitWithCodeTwo) {
  StreamScene scene = stream_test::DefaultScene(0.0);
  Write("robot.csv", stream_test::RobotCsv(scene));
  scene.camera_start_s = 100.0;
  scene.duration_s = 110.0;
  Write("camera.csv", stream_test::CameraCsv(scene));
  testing::RunResult r = Run(StreamFlags() + " --out=" + Path("out"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("do not overlap"));
  EXPECT_FALSE(std::filesystem::exists(Path("out/dataset.yaml")));

  Write("camera.csv", "0.5,0,0,0,0,0,0,1\n0.4,0,0,0,0,0,0,1\n");
  r = Run(StreamFlags() + " --out=" + Path("out"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("camera.csv:2"));
  EXPECT_THAT(r.err, HasSubstr("goes backwards"));

  r = Run("import --from=streams --camera=" + Path("camera.csv") +
          " --out=" + Path("out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--robot"));

  r = Run(StreamFlags() + " --camera_pose=cam2target --out=" + Path("out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--camera_pose"));
}

TEST_F(ImportStreamsCliTest, AFolderOfSeveralCsvsPointsToStreams) {
  std::filesystem::create_directories(Path("logs"));
  Write("logs/robot.csv", "1,0,0,0,0,0,0,1\n");
  Write("logs/camera.csv", "1,0,0,0,0,0,0,1\n");
  const testing::RunResult r = Run("import --from=csv --in=" + Path("logs") +
                                   " --out=" + Path("out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("camera.csv, robot.csv"));
  EXPECT_THAT(r.err, HasSubstr("--from=streams"));
}

}  // namespace
}  // namespace handeye
