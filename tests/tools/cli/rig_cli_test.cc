// A camera rig end to end, as a user runs it: `handeye simulate
// --cameras=2` (corners, and rendered images), `handeye calibrate` on it
// (result.yaml with every camera's transform, the shared one and the
// derived camera-to-camera transform; report.html with a section per
// camera and the rig), `handeye detect` on its rendered images, and the
// refusals with exit code 2.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "core/camera.h"
#include "core/rig.h"
#include "core/rotation.h"
#include "core/target.h"
#include "io/formats/dataset_io.h"
#include "io/vision/render.h"
#include "tests/stat_windows.h"
#include "tests/tools/cli/cli_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using testing::ReadAll;
using testing::RunHandeye;
using testing::RunResult;

class RigCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("handeye_rig_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Path(const std::string& name) const {
    return (dir_ / name).string();
  }
  std::filesystem::path dir_;
};

double StdOf(const YAML::Node& result, const std::string& name) {
  for (const YAML::Node& row : result["uncertainty"]["parameters"]) {
    if (row["name"].as<std::string>() == name) return row["std"].as<double>();
  }
  return NAN;
}

TEST_F(RigCli, SimulatesAndCalibratesAStereoPair) {
  const RunResult sim = RunHandeye(
      dir_, "simulate --cameras=2 --baseline_mm=120 --views=10 --seed=3 "
            "--out=" + Path("sim"));
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  Dataset d;
  std::string error;
  ASSERT_TRUE(ReadDataset(Path("sim/dataset.yaml"), &d, nullptr, &error))
      << error;
  ASSERT_EQ(d.cameras.size(), 2u);
  ASSERT_TRUE(d.ground_truth.has_value());
  const Rigid3d truth = CameraFromCamera(d.ground_truth->cameras[0].second,
                                         d.ground_truth->cameras[1].second);
  EXPECT_NEAR(truth.translation.norm(), 0.12, 1e-9);

  const RunResult cal = RunHandeye(
      dir_, "calibrate --dataset=" + Path("sim/dataset.yaml") +
                " --out=" + Path("cal"));
  ASSERT_EQ(cal.exit_code, 0) << cal.out << cal.err;
  EXPECT_THAT(cal.out, HasSubstr("camera 'left'"));
  EXPECT_THAT(cal.out, HasSubstr("left_from_right"));
  const std::string text = ReadAll(Path("cal/result.yaml"));
  for (const char* key :
       {"flange_from_left:", "flange_from_right:", "base_from_target:",
        "derived:", "left_from_right.tx",
        "ros_static_transform_publisher.left_from_right"}) {
    EXPECT_THAT(text, HasSubstr(key));
  }
  const YAML::Node result = YAML::Load(text);
  const YAML::Node t = result["derived"]["left_from_right"]["t"];
  ASSERT_TRUE(t.IsSequence());
  for (int i = 0; i < 3; ++i) {
    const std::string axis = std::string(".t") + "xyz"[i];
    const double sd = StdOf(result, "left_from_right" + axis) * 1e-3;
    ASSERT_GT(sd, 0.0);
    EXPECT_LT(std::abs(t[i].as<double>() - truth.translation[i]), 5.0 * sd)
        << axis;
  }
  const std::string html = ReadAll(Path("cal/report.html"));
  EXPECT_THAT(html, HasSubstr("Camera left"));
  EXPECT_THAT(html, HasSubstr("Camera right"));
  EXPECT_THAT(html, HasSubstr("id=\"rig\""));
  EXPECT_THAT(html, HasSubstr("left_from_right"));
  // Each camera's residuals over its own 1600 x 1200 image, and the
  // leave-one-out section named for what it holds out (a robot pose).
  for (const char* id : {"left", "right"}) {
    const std::string heading =
        std::string("Over the image of camera ") + id + "</h3>";
    const size_t at = html.find(heading);
    ASSERT_NE(at, std::string::npos) << heading;
    const std::string figure = html.substr(at, html.find("</figure>", at) - at);
    EXPECT_THAT(figure, HasSubstr("1600 × 1200 px image"));
    EXPECT_THAT(figure, HasSubstr("540 kept corners"));  // 10 poses x 54
  }
  EXPECT_THAT(html, ::testing::Not(HasSubstr("image size is not known")));
  EXPECT_THAT(html, HasSubstr("Leave-one-robot-pose-out"));
  EXPECT_THAT(html, HasSubstr("held-out robot pose / camera"));
  EXPECT_THAT(html, ::testing::Not(HasSubstr("Leave-one-view-out")));
  // Navigation: every link of the rig page's <nav> has its section.
  const size_t nav = html.find("<nav>");
  ASSERT_NE(nav, std::string::npos);
  const std::string links = html.substr(nav, html.find("</nav>") - nav);
  EXPECT_THAT(links, HasSubstr("#camera-left"));
  EXPECT_THAT(links, HasSubstr("#camera-right"));
  for (size_t at = links.find("href=\"#"); at != std::string::npos;
       at = links.find("href=\"#", at + 1)) {
    const size_t end = links.find('"', at + 7);
    const std::string id = links.substr(at + 7, end - at - 7);
    EXPECT_THAT(html, HasSubstr("<section id=\"" + id + "\""))
        << "nav link #" << id;
  }
  // The setup names the rig's unknowns, not the single camera's.
  const size_t setup = html.find("<section id=\"setup\"");
  const std::string setup_text =
      html.substr(setup, html.find("</section>", setup) - setup);
  EXPECT_THAT(setup_text, HasSubstr("flange_from_right"));
  EXPECT_THAT(setup_text, HasSubstr("base_from_target"));
  EXPECT_THAT(setup_text, ::testing::Not(HasSubstr("flange_from_camera")));

  // The result reads back: `handeye report` renders the same rig page.
  const RunResult report = RunHandeye(
      dir_, "report --result=" + Path("cal/result.yaml") + " --out=" +
                Path("again.html"));
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const std::string again = ReadAll(Path("again.html"));
  EXPECT_THAT(again, HasSubstr("Camera right"));
  EXPECT_THAT(again, HasSubstr("id=\"rig\""));
  EXPECT_THAT(again, HasSubstr("Over the image of camera right</h3>"));
  EXPECT_THAT(again, ::testing::Not(HasSubstr("image size is not known")));
}

// Rendering ten 1600x1200 images and detecting them takes seconds: in the
// long suite only (HANDEYE_LONG_TESTS=1).
TEST_F(RigCli, DetectsTheCornersOfRenderedImagesPerCamera) {
  if (!testing::LongTests()) GTEST_SKIP() << "HANDEYE_LONG_TESTS=1 runs it";
  const RunResult sim = RunHandeye(
      dir_, "simulate --cameras=2 --views=5 --seed=4 --render --setup="
            "eye_to_hand --out=" + Path("sim"));
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_TRUE(std::filesystem::exists(Path("sim/images/001_right.png")));
  const RunResult cal = RunHandeye(
      dir_, "calibrate --overlays --dataset=" + Path("sim/dataset.yaml") +
                " --out=" + Path("cal"));
  ASSERT_EQ(cal.exit_code, 0) << cal.out << cal.err;
  // One overlay per camera and view.
  EXPECT_TRUE(std::filesystem::exists(Path("cal/overlays/001_left.png")));
  EXPECT_TRUE(std::filesystem::exists(Path("cal/overlays/001_right.png")));
  const std::string text = ReadAll(Path("cal/result.yaml"));
  EXPECT_THAT(text, HasSubstr("base_from_left:"));
  EXPECT_THAT(text, HasSubstr("flange_from_target:"));
  const YAML::Node result = YAML::Load(text);
  EXPECT_LT(result["residuals"]["rms_px"].as<double>(), 1.0);
}

// The corners of camera `k`'s view in `sample` of an eye-in-hand rig as the
// simulator rendered them: the ground-truth chain projected through the
// camera, indexed by corner id.
std::vector<Eigen::Vector2d> TrueCorners(const Dataset& d, const Sample& s,
                                         int k) {
  // The recorded joints are the true ones (no joint noise) and the
  // nominal robot the true one (no DH errors).
  Rigid3d base_from_flange;
  EXPECT_TRUE(SampleBaseFromFlange(d, s, &base_from_flange));
  const Rigid3d camera_from_target =
      d.ground_truth->cameras[k].second.Inverse() *
      base_from_flange.Inverse() * d.ground_truth->world_side;
  std::vector<Eigen::Vector2d> out;
  for (const Eigen::Vector3d& p : CornersInTarget(*d.target)) {
    Eigen::Vector2d uv(NAN, NAN);
    Project(d.cameras[k].model, camera_from_target * p, &uv);
    out.push_back(uv);
  }
  return out;
}

// The pose a refined unknown of result.yaml gives.
Rigid3d RefinedPose(const YAML::Node& result, const std::string& name) {
  const YAML::Node node = result["refined"][name];
  const std::vector<double> q = node["q_wxyz"].as<std::vector<double>>();
  const std::vector<double> t = node["t"].as<std::vector<double>>();
  return Rigid3d(Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized(),
                 Eigen::Vector3d(t[0], t[1], t[2]));
}

// Render -> detect -> calibrate on a small stereo rig (4 robot poses): each
// view's detected corners against the projected truth, and the refined
// unknowns against the simulated ones within their standard deviations.
TEST_F(RigCli, DetectWritesEachViewsCornersAndCalibrateRecoversTheTruth) {
  const RunResult sim = RunHandeye(
      dir_, "simulate --cameras=2 --views=4 --seed=4 --render --out=" +
                Path("sim"));
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const RunResult det = RunHandeye(
      dir_, "detect --dataset=" + Path("sim/dataset.yaml") +
                " --out=" + Path("det"));
  ASSERT_EQ(det.exit_code, 0) << det.out << det.err;
  EXPECT_THAT(det.out, HasSubstr("a rig of 2 cameras"));
  EXPECT_THAT(det.out, HasSubstr("camera 'left': target found in 4 of 4 "
                                 "images, 216 corners"));
  EXPECT_THAT(det.out, HasSubstr("camera 'right': target found in 4 of 4 "
                                 "images, 216 corners"));
  Dataset truth, detected;
  std::string error;
  ASSERT_TRUE(ReadDataset(Path("sim/dataset.yaml"), &truth, nullptr, &error))
      << error;
  ASSERT_TRUE(ReadDataset(Path("det/dataset.yaml"), &detected, nullptr,
                          &error))
      << error;
  ASSERT_EQ(detected.cameras.size(), 2u);
  ASSERT_EQ(detected.samples.size(), truth.samples.size());
  ASSERT_TRUE(detected.ground_truth.has_value());  // kept

  // A 9x6 board seen half-turned is labelled from the other end: corner i
  // at the position of corner N-1-i, the board turned by pi about its
  // centre (checked here on the board's own points).
  const std::vector<Eigen::Vector3d> points = CornersInTarget(*truth.target);
  const int n = static_cast<int>(points.size());
  ASSERT_EQ(n, 54);
  const Eigen::Vector3d centre = 0.5 * (points.front() + points.back());
  const Rigid3d turned(
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ())),
      Eigen::Vector3d(2.0 * centre.x(), 2.0 * centre.y(), 0.0));
  for (int i = 0; i < n; ++i) {
    ASSERT_LT((turned * points[i] - points[n - 1 - i]).norm(), 1e-12);
  }
  double worst_px = 0.0;
  for (size_t s = 0; s < truth.samples.size(); ++s) {
    const Sample& sample = detected.samples[s];
    ASSERT_EQ(sample.views.size(), 2u) << sample.id;
    for (const CameraView& view : sample.views) {
      const int k = RigCameraIndex(detected, view.camera);
      ASSERT_GE(k, 0);
      EXPECT_EQ(view.image, "../sim/images/" + sample.id + "_" +
                                view.camera + ".png");
      ASSERT_EQ(view.corners.size(), 54u) << sample.id << "/" << view.camera;
      const std::vector<Eigen::Vector2d> projected =
          TrueCorners(truth, truth.samples[s], k);
      double as_labelled = 0.0, half_turned = 0.0;
      for (const CornerObservation& c : view.corners) {
        as_labelled =
            std::max(as_labelled, (c.uv - projected[c.id]).norm());
        half_turned =
            std::max(half_turned, (c.uv - projected[n - 1 - c.id]).norm());
      }
      const double error_px = std::min(as_labelled, half_turned);
      EXPECT_LT(error_px, 0.1) << sample.id << "/" << view.camera;
      worst_px = std::max(worst_px, error_px);
    }
  }
  RecordProperty("worst_corner_error_px", std::to_string(worst_px));

  const RunResult cal = RunHandeye(
      dir_, "calibrate --loo=false --dataset=" + Path("det/dataset.yaml") +
                " --out=" + Path("cal"));
  ASSERT_EQ(cal.exit_code, 0) << cal.out << cal.err;
  const YAML::Node result = YAML::Load(ReadAll(Path("cal/result.yaml")));
  // 3 unknowns x 6 components, each within its two-sided window.
  const double z =
      testing::NormalQuantile(1.0 - testing::kFalseAlarmRate / (2.0 * 18));
  const GroundTruth& gt = *truth.ground_truth;
  // The shared target pose in the labelling calibrate settled on.
  const Rigid3d estimated_target = RefinedPose(result, "base_from_target");
  const Rigid3d target_turned = gt.world_side * turned;
  const bool turned_labels =
      RotationDistance(estimated_target.RotationMatrix(),
                       target_turned.RotationMatrix()) <
      RotationDistance(estimated_target.RotationMatrix(),
                       gt.world_side.RotationMatrix());
  std::vector<std::pair<std::string, Rigid3d>> unknowns = {
      {"flange_from_left", gt.cameras[0].second},
      {"flange_from_right", gt.cameras[1].second},
      {"base_from_target", turned_labels ? target_turned : gt.world_side}};
  for (const auto& [name, expected] : unknowns) {
    const Rigid3d estimate = RefinedPose(result, name);
    // The covariance tangent: R <- R Exp(r), t <- t + dt.
    const Eigen::Vector3d r = LogSO3(expected.RotationMatrix().transpose() *
                                     estimate.RotationMatrix());
    const Eigen::Vector3d dt = estimate.translation - expected.translation;
    for (int i = 0; i < 3; ++i) {
      const std::string axis(1, "xyz"[i]);
      const double r_std = StdOf(result, name + ".r" + axis) * kDegToRad;
      const double t_std = StdOf(result, name + ".t" + axis) * 1e-3;
      ASSERT_GT(r_std, 0.0) << name << ".r" << axis;
      ASSERT_GT(t_std, 0.0) << name << ".t" << axis;
      EXPECT_LT(std::abs(r[i]), z * r_std) << name << ".r" << axis;
      EXPECT_LT(std::abs(dt[i]), z * t_std) << name << ".t" << axis;
    }
  }

  // Without intrinsics, each camera's are calibrated from its own views.
  std::string text = ReadAll(Path("sim/dataset.yaml"));
  for (size_t at = text.find("    intrinsics:"); at != std::string::npos;
       at = text.find("    intrinsics:")) {
    text.erase(at, text.find('\n', at) + 1 - at);
  }
  std::ofstream(Path("sim/no_intrinsics.yaml")) << text;
  const RunResult own = RunHandeye(
      dir_, "detect --dataset=" + Path("sim/no_intrinsics.yaml") +
                " --out=" + Path("own"));
  ASSERT_EQ(own.exit_code, 0) << own.out << own.err;
  Dataset calibrated;
  ASSERT_TRUE(ReadDataset(Path("own/dataset.yaml"), &calibrated, nullptr,
                          &error))
      << error;
  for (size_t k = 0; k < 2; ++k) {
    const CameraModel& m = calibrated.cameras[k].model;
    const CameraModel& t = truth.cameras[k].model;
    ASSERT_TRUE(m.HasIntrinsics()) << calibrated.cameras[k].id;
    EXPECT_NEAR(m.fx, t.fx, 3.0) << calibrated.cameras[k].id;
    EXPECT_NEAR(m.fy, t.fy, 3.0) << calibrated.cameras[k].id;
    EXPECT_NEAR(m.cx, t.cx, 1.0) << calibrated.cameras[k].id;
    EXPECT_NEAR(m.cy, t.cy, 1.0) << calibrated.cameras[k].id;
  }

  // A view whose image shows no board (rendered behind the camera) is
  // listed as <sample>/<camera> with the reason and keeps no corners; the
  // other camera's view of that robot pose keeps its own.
  std::string png;
  ASSERT_TRUE(RenderTargetPng(truth.cameras[1].model, *truth.target,
                              Rigid3d(Eigen::Quaterniond::Identity(),
                                      Eigen::Vector3d(0.0, 0.0, -1.0)),
                              RenderOptions(), &png, &error))
      << error;
  std::ofstream(Path("sim/images/002_right.png"), std::ios::binary) << png;
  const RunResult blank = RunHandeye(
      dir_, "detect --dataset=" + Path("sim/dataset.yaml") +
                " --out=" + Path("blank"));
  ASSERT_EQ(blank.exit_code, 0) << blank.out << blank.err;
  EXPECT_THAT(blank.out, HasSubstr("camera 'right': target found in 3 of 4 "
                                   "images, 162 corners"));
  EXPECT_THAT(blank.out, HasSubstr("no target in \"002/right\": no "
                                   "chessboard found in images/002_right.png"));
  Dataset partial;
  ASSERT_TRUE(ReadDataset(Path("blank/dataset.yaml"), &partial, nullptr,
                          &error))
      << error;
  const Sample& second = partial.samples[1];
  ASSERT_EQ(second.id, "002");
  ASSERT_EQ(second.views.size(), 2u);
  EXPECT_EQ(second.views[0].corners.size(), 54u);
  EXPECT_TRUE(second.views[1].corners.empty());
  EXPECT_EQ(second.views[1].image, "../sim/images/002_right.png");

  // A view's image missing: refused naming the view and the path, nothing
  // written.
  std::filesystem::remove(Path("sim/images/003_right.png"));
  const RunResult missing = RunHandeye(
      dir_, "detect --dataset=" + Path("sim/dataset.yaml") +
                " --out=" + Path("none"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("\"003/right\""));
  EXPECT_THAT(missing.err, HasSubstr("images/003_right.png"));
  EXPECT_FALSE(std::filesystem::exists(Path("none/dataset.yaml")));
}

TEST_F(RigCli, RefusesBadRigsAndLeftOutFeaturesWithExitCode2) {
  ASSERT_EQ(RunHandeye(dir_, "simulate --cameras=2 --views=6 --out=" +
                                 Path("sim"))
                .exit_code,
            0);
  std::string text = ReadAll(Path("sim/dataset.yaml"));
  const std::string right = "camera: \"right\"";
  text.replace(text.find(right), right.size(), "camera: \"middle\"");
  std::ofstream(Path("bad.yaml")) << text;
  RunResult r = RunHandeye(dir_, "calibrate --dataset=" + Path("bad.yaml") +
                                     " --out=" + Path("cal"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown camera 'middle'"));
  EXPECT_THAT(r.err, HasSubstr("\"001\""));
  EXPECT_FALSE(std::filesystem::exists(Path("cal/result.yaml")));

  ASSERT_EQ(RunHandeye(dir_, "simulate --cameras=2 --views=6 --robot=none "
                             "--out=" + Path("poses"))
                .exit_code,
            0);
  r = RunHandeye(dir_, "calibrate --robot_noise=joints --dataset=" +
                           Path("poses/dataset.yaml") + " --out=" +
                           Path("cal"));
  // A rig simulated with --robot=none records poses, not joints: joint
  // noise has nothing to correct, said as for one camera.
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("joint corrections needs the robot model"));
  EXPECT_FALSE(std::filesystem::exists(Path("cal/result.yaml")));
  r = RunHandeye(dir_, "simulate --cameras=17 --out=" + Path("sim2"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("cameras must be in 1..16"));
}

// The QA verdict on a rig: PASS in the report's verdict, and --qa_strict
// exits 4 when a camera's reprojection RMS is above a limit set below the
// simulated noise (0.3 px per axis: 0.42 px per corner).
TEST_F(RigCli, QaStrictOnARigExitsFourOnAFailedCheck) {
  ASSERT_EQ(RunHandeye(dir_, "simulate --cameras=2 --views=8 --seed=5 "
                             "--out=" + Path("sim"))
                .exit_code,
            0);
  RunResult r = RunHandeye(dir_, "calibrate --qa_strict --loo=false "
                                 "--dataset=" + Path("sim/dataset.yaml") +
                                 " --out=" + Path("cal"));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("QA PASS"));
  EXPECT_THAT(ReadAll(Path("cal/report.html")),
              HasSubstr("reprojection RMS (camera right)"));
  r = RunHandeye(dir_, "calibrate --qa_strict --loo=false --qa_max_rms_px="
                       "0.2 --dataset=" + Path("sim/dataset.yaml") +
                       " --out=" + Path("cal2"));
  EXPECT_EQ(r.exit_code, 4) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr("reprojection RMS (camera left)"));
}

}  // namespace
}  // namespace handeye
