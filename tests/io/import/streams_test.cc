// io/import/import_streams.h: two simulated streams (robot 100 Hz exact,
// camera 30 Hz with 0.05 deg / 0.3 mm noise per axis) whose clocks differ by
// a known offset; the recovered offset and the hand-eye transform solved
// from the imported samples against the simulation's truth; gaps, no
// overlap, unsorted and duplicate stamps, header orders, directions.
#include "io/import/import_streams.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/axyb_mapping.h"
#include "core/closed_form.h"
#include "core/rotation.h"
#include "tests/io/import/import_test_util.h"
#include "tests/io/import/stream_test_util.h"
#include "tests/stat_windows.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using import_test::TempDir;
using import_test::WriteFile;
using stream_test::StreamScene;

struct Imported {
  bool ok = false;
  Dataset dataset;
  StreamImportSummary summary;
  std::vector<std::string> notes;
  std::string error;
};

Imported Import(const TempDir& tmp, const std::string& robot_csv,
                const std::string& camera_csv,
                const StreamImportOptions& options = StreamImportOptions()) {
  WriteFile(tmp.Sub("robot.csv"), robot_csv);
  WriteFile(tmp.Sub("camera.csv"), camera_csv);
  Imported r;
  r.ok = ImportStreams(tmp.Sub("robot.csv"), tmp.Sub("camera.csv"), options,
                       &r.dataset, &r.summary, &r.notes, &r.error);
  return r;
}

// flange_from_camera from the imported samples by the closed form, an
// estimator independent of the importer's offset search.
Rigid3d SolveFlangeFromCamera(const Dataset& d) {
  std::vector<Rigid3d> a, b;
  for (const Sample& s : d.samples) {
    a.push_back(AxybA(d.setup, *s.base_from_flange));
    b.push_back(AxybB(*s.camera_from_target));
  }
  Rigid3d x, y, robot_side, world_side;
  ClosedFormSummary summary;
  EXPECT_TRUE(SolveAxyb(a, b, ClosedFormOptions(), &x, &y, &summary))
      << summary.message;
  AxybToNamed(d.setup, x, y, &robot_side, &world_side);
  return robot_side;
}

void ExpectCalibrated(const Imported& r, const StreamScene& scene) {
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_TRUE(r.dataset.time_offset.has_value());
  EXPECT_NEAR(r.dataset.time_offset->value_s, scene.offset_s, 3e-3);
  EXPECT_GT(r.dataset.time_offset->std_s, 0.0);
  EXPECT_LT(r.dataset.time_offset->std_s, 3e-3);
  const Rigid3d x = SolveFlangeFromCamera(r.dataset);
  EXPECT_LT(RotationAngle(Eigen::Quaterniond(
                x.rotation.conjugate() * scene.flange_from_camera.rotation)),
            0.1 * M_PI / 180.0);
  EXPECT_LT((x.translation - scene.flange_from_camera.translation).norm(),
            1e-3);
}

TEST(ImportStreamsTest, RecoversTheClockOffsetAndTheHandEye) {
  for (double offset : {-0.050, 0.0, 0.037}) {
    SCOPED_TRACE(offset);
    TempDir tmp;
    const StreamScene scene = stream_test::DefaultScene(offset);
    const Imported r = Import(tmp, stream_test::RobotCsv(scene),
                              stream_test::CameraCsv(scene));
    ExpectCalibrated(r, scene);
    EXPECT_EQ(r.summary.selected, 300);
    EXPECT_EQ(int(r.dataset.samples.size()), 300);
    EXPECT_GT(r.summary.paired, 800);
    EXPECT_EQ(r.summary.in_gaps, 0);
  }
}

TEST(ImportStreamsTest, AGapInTheRobotStreamDropsTheCameraSamplesInIt) {
  TempDir tmp;
  StreamScene scene = stream_test::DefaultScene(0.02);
  scene.gap_begin_s = 10.0;
  scene.gap_end_s = 12.0;
  StreamImportOptions options;
  options.max_samples = 2000;  // keep every paired sample
  const Imported r = Import(tmp, stream_test::RobotCsv(scene),
                            stream_test::CameraCsv(scene), options);
  ExpectCalibrated(r, scene);
  // About 2 s x 30 Hz camera samples fall in the gap (robot rows 9.99 and
  // 12.00 bound it).
  EXPECT_NEAR(r.summary.in_gaps, 60, 2);
  for (const Sample& s : r.dataset.samples) {
    const double robot_time = (std::stoi(s.id) / scene.camera_hz) +
                              scene.camera_start_s + scene.offset_s;
    EXPECT_FALSE(robot_time > 9.99 && robot_time < 12.0) << s.id;
  }
  EXPECT_EQ(r.summary.selected, r.summary.paired);
}

TEST(ImportStreamsTest, StreamsThatDoNotOverlapAreRefused) {
  TempDir tmp;
  StreamScene scene = stream_test::DefaultScene(0.0);
  const std::string robot = stream_test::RobotCsv(scene);
  scene.camera_start_s = 100.0;
  scene.duration_s = 130.0;
  const Imported r = Import(tmp, robot, stream_test::CameraCsv(scene));
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.error, HasSubstr("do not overlap"));
  EXPECT_THAT(r.error, HasSubstr("robot.csv"));
  EXPECT_THAT(r.error, HasSubstr("camera.csv"));
  EXPECT_FALSE(r.summary.undetermined);
}

TEST(ImportStreamsTest, UnsortedAndDuplicateStampsAreRefusedWithTheLine) {
  TempDir tmp;
  const StreamScene scene = stream_test::DefaultScene(0.0);
  const std::string camera = "t,x,y,z,qx,qy,qz,qw\n" +
                             stream_test::Row(0.0, Rigid3d()) +
                             stream_test::Row(0.5, Rigid3d()) +
                             stream_test::Row(0.4, Rigid3d());
  Imported r = Import(tmp, stream_test::RobotCsv(scene), camera);
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.error, HasSubstr("camera.csv:4"));
  EXPECT_THAT(r.error, HasSubstr("goes backwards"));
  EXPECT_THAT(r.error, HasSubstr("line 3"));

  const std::string robot = stream_test::Row(1.0, Rigid3d()) +
                            stream_test::Row(1.0, Rigid3d());
  r = Import(tmp, robot, stream_test::CameraCsv(scene));
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.error, HasSubstr("robot.csv:2"));
  EXPECT_THAT(r.error, HasSubstr("repeats"));

  r = Import(tmp, "t,x,y,z,qx,qy,qz\n1,0,0,0,0,0,0\n",
             stream_test::CameraCsv(scene));
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.error, HasSubstr("robot.csv:1"));
  EXPECT_THAT(r.error, HasSubstr("'qw'"));

  r = Import(tmp, "1,0,0,0,0,0,0,0\n2,0,0,0,0,0,0,1\n",
             stream_test::CameraCsv(scene));
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.error, HasSubstr("robot.csv:1"));
}

// The camera stream as target_from_camera with a `qw`-first header, the robot
// as flange_from_base, separated by blanks: the same answer.
TEST(ImportStreamsTest, HeaderOrderAndPoseDirections) {
  TempDir tmp;
  const StreamScene scene = stream_test::DefaultScene(0.037);
  // The robot without a header, blank-separated, flange_from_base.
  std::string robot = "# no header: t x y z qx qy qz qw\n";
  {
    const std::string rows = stream_test::RobotCsv(scene);
    size_t begin = rows.find('\n') + 1;
    while (begin < rows.size()) {
      const size_t end = rows.find('\n', begin);
      double v[8];
      std::sscanf(rows.c_str() + begin, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf",
                  &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7]);
      const Rigid3d inverse =
          Rigid3d(Eigen::Quaterniond(v[7], v[4], v[5], v[6]),
                  Eigen::Vector3d(v[1], v[2], v[3]))
              .Inverse();
      std::string row = stream_test::Row(v[0], inverse);
      for (char& c : row) {
        if (c == ',') c = ' ';
      }
      robot += row;
      begin = end + 1;
    }
  }
  std::string camera = "time,qw,qx,qy,qz,x,y,z\n";
  {
    const std::string rows = stream_test::CameraCsv(scene);
    size_t begin = 0;
    while (begin < rows.size()) {
      const size_t end = rows.find('\n', begin);
      double v[8];
      std::sscanf(rows.c_str() + begin, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf",
                  &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7]);
      const Rigid3d target_from_camera =
          Rigid3d(Eigen::Quaterniond(v[7], v[4], v[5], v[6]),
                  Eigen::Vector3d(v[1], v[2], v[3]))
              .Inverse();
      const Eigen::Quaterniond& q = target_from_camera.rotation;
      const Eigen::Vector3d& p = target_from_camera.translation;
      char buffer[256];
      std::snprintf(buffer, sizeof(buffer),
                    "%.9f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", v[0],
                    q.w(), q.x(), q.y(), q.z(), p.x(), p.y(), p.z());
      camera += buffer;
      begin = end + 1;
    }
  }
  StreamImportOptions options;
  options.camera_pose = StreamImportOptions::CameraPose::kTargetFromCamera;
  options.robot_pose = StreamImportOptions::RobotPose::kFlangeFromBase;
  const Imported r = Import(tmp, robot, camera, options);
  ExpectCalibrated(r, scene);
}

TEST(ImportStreamsTest, AGivenOffsetIsUsedAsIs) {
  TempDir tmp;
  const StreamScene scene = stream_test::DefaultScene(0.037);
  StreamImportOptions options;
  options.time_offset_s = 0.037;
  options.max_samples = 50;
  const Imported r = Import(tmp, stream_test::RobotCsv(scene),
                            stream_test::CameraCsv(scene), options);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.dataset.time_offset->value_s, 0.037);
  EXPECT_EQ(r.dataset.time_offset->std_s, 0.0);
  EXPECT_THAT(r.dataset.time_offset->method, HasSubstr("given"));
  EXPECT_EQ(r.dataset.samples.size(), 50u);
  // A robot pose paired with camera row j is the robot at its stamp + offset.
  for (const Sample& s : r.dataset.samples) {
    const double t = std::stoi(s.id) / scene.camera_hz +
                     scene.camera_start_s + 0.037;
    EXPECT_LT((s.base_from_flange->translation -
               stream_test::RobotPose(t).translation).norm(), 1e-4);
  }
}

TEST(ImportStreamsTest, OptionsAreChecked) {
  StreamImportOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error));
  options.max_gap_s = 0.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("max_gap_s"));
  options = StreamImportOptions();
  options.max_samples = 2;
  EXPECT_FALSE(options.IsValid(&error));
  StreamImportOptions::CameraPose camera;
  EXPECT_FALSE(ParseCameraPose("cam2target", &camera));
  EXPECT_TRUE(ParseCameraPose("target_from_camera", &camera));
}

TEST(ImportStreamsTest, WritesAPoseOnlyDatasetWithTheOffset) {
  TempDir tmp;
  const StreamScene scene = stream_test::DefaultScene(-0.05);
  WriteFile(tmp.Sub("robot.csv"), stream_test::RobotCsv(scene));
  WriteFile(tmp.Sub("camera.csv"), stream_test::CameraCsv(scene));
  StreamImportOptions options;
  options.max_samples = 40;
  StreamImportSummary summary;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportStreamsAndWrite(tmp.Sub("robot.csv"), tmp.Sub("camera.csv"),
                                    options, tmp.Sub("out"), &summary, &notes,
                                    &error))
      << error;
  std::ifstream in(tmp.Sub("out/dataset.yaml"));
  const std::string text((std::istreambuf_iterator<char>(in)),
                         std::istreambuf_iterator<char>());
  EXPECT_THAT(text, HasSubstr("time_offset: {value_s: -0.0"));
  EXPECT_THAT(text, HasSubstr("camera_from_target"));
}

// Rotation-free motion cannot fix the offset: refused as undetermined (exit
// code 3 on the command line), not answered.
TEST(ImportStreamsTest, NoRotationLeavesTheOffsetUndetermined) {
  TempDir tmp;
  std::string robot, camera;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k / 100.0;
    robot += stream_test::Row(
        t, Rigid3d(Eigen::Quaterniond::Identity(),
                   Eigen::Vector3d(0.5 + 0.1 * std::sin(t), 0.1, 0.5)));
  }
  for (int j = 0; j < 290; ++j) {
    const double t = 0.2 + j / 30.0;
    camera += stream_test::Row(
        t, Rigid3d(Eigen::Quaterniond::Identity(),
                   Eigen::Vector3d(0.1 * std::sin(t), 0.0, 0.5)));
  }
  const Imported r = Import(tmp, robot, camera);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.summary.undetermined);
  EXPECT_THAT(r.error, HasSubstr("too little rotation"));
}

// The reported std against the scatter of the estimate: the mean of
// ((estimate - truth) / std)^2 over independent noise draws is a mean of
// chi2(1) draws. 24 trials (HANDEYE_LONG_TESTS=1: 60): the window of
// their mean, [0.34, 2.13] at the false-alarm rate, leaves out a std 2x
// too large (mean 0.25) or 2x too small (mean 4).
TEST(ImportStreamsTest, TheOffsetStdMatchesItsScatter) {
  const int trials = testing::LongTests() ? 60 : 24;
  double sum = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    TempDir tmp;
    StreamScene scene = stream_test::DefaultScene(0.011 * trial - 0.02);
    scene.duration_s = 15.0;
    StreamImportOptions options;
    options.max_samples = 10;
    const Imported r = Import(tmp, stream_test::RobotCsv(scene),
                              stream_test::CameraCsv(scene), options);
    ASSERT_TRUE(r.ok) << r.error;
    const double z = (r.dataset.time_offset->value_s - scene.offset_s) /
                     r.dataset.time_offset->std_s;
    sum += z * z;
  }
  const testing::Window window = testing::MeanChiSquareWindow(1, trials);
  EXPECT_TRUE(window.Contains(sum / trials)) << sum / trials << " " << window;
}

}  // namespace
}  // namespace handeye
