// `handeye simulate --cameras=2` with each of the scene's flags, as a user
// runs it: the written dataset read back and every camera's corners checked
// against the projection through that camera's own ground-truth unknown
// (flange_from_<id> / base_from_<id> and the shared one) at the recorded
// robot pose; bad views, joint noise, DH errors, outliers and distortion
// each found where they should be; rendered images detected and compared
// with the true robot's pose; and `handeye calibrate` on a rig with bad
// views, which sets aside exactly the bad samples' views.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "core/camera.h"
#include "core/kinematics.h"
#include "core/rig.h"
#include "core/rotation.h"
#include "core/target.h"
#include "io/formats/dataset_io.h"
#include "tests/tools/cli/cli_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using testing::ReadAll;
using testing::RunResult;

class SimulateRigCli : public testing::CliTest {
 protected:
  SimulateRigCli() : CliTest("simrig") {}
  // simulate --cameras=2 with `flags` into DIR/`name`, read back.
  Dataset Simulate(const std::string& name, const std::string& flags) {
    const RunResult r =
        Run("simulate --cameras=2 --out=" + Path(name) + " " + flags);
    EXPECT_EQ(r.exit_code, 0) << flags << ": " << r.err;
    Dataset d;
    std::string error;
    EXPECT_TRUE(ReadDataset(Path(name + "/dataset.yaml"), &d, nullptr, &error))
        << error;
    return d;
  }
};

// The recorded robot pose of a sample: its pose, or its joints through
// `robot` (the true one of the ground truth, or the nominal one).
Rigid3d RecordedPose(const Sample& s, const RobotModel* robot) {
  if (s.base_from_flange.has_value()) return *s.base_from_flange;
  return ForwardKinematics(*robot, *s.joints);
}

// camera_from_target of camera k at `base_from_flange`, from the file's
// ground truth (core/rig.h's unknowns).
Rigid3d CameraFromTarget(const Dataset& d, int k,
                         const Rigid3d& base_from_flange) {
  const GroundTruth& gt = *d.ground_truth;
  const Rigid3d& own = gt.cameras.at(k).second;
  return d.setup == Setup::kEyeInHand
             ? own.Inverse() * base_from_flange.Inverse() * gt.world_side
             : own.Inverse() * base_from_flange * gt.robot_side;
}

// |observed - projected| of every corner of camera k's view, projected
// through `model`.
std::vector<double> Residuals(const Dataset& d, const Sample& s, int k,
                              const CameraModel& model,
                              const Rigid3d& base_from_flange) {
  const std::vector<Eigen::Vector3d> points = CornersInTarget(*d.target);
  const Rigid3d camera_from_target = CameraFromTarget(d, k, base_from_flange);
  std::vector<double> out;
  for (const CornerObservation& c : s.views.at(k).corners) {
    Eigen::Vector2d uv(NAN, NAN);
    EXPECT_TRUE(Project(model, camera_from_target * points.at(c.id), &uv));
    out.push_back((c.uv - uv).norm());
  }
  return out;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}
double Max(const std::vector<double>& v) {
  return v.empty() ? NAN : *std::max_element(v.begin(), v.end());
}

// The rig's shape: two cameras named left and right, a view of each in
// every sample with the whole board, each camera's unknown in the truth.
void ExpectTwoCameraRig(const Dataset& d, int views) {
  ASSERT_EQ(d.cameras.size(), 2u);
  EXPECT_EQ(d.cameras[0].id, "left");
  EXPECT_EQ(d.cameras[1].id, "right");
  ASSERT_TRUE(d.ground_truth.has_value());
  ASSERT_EQ(d.ground_truth->cameras.size(), 2u);
  EXPECT_EQ(d.ground_truth->cameras[1].first, "right");
  ASSERT_EQ(static_cast<int>(d.samples.size()), views);
  const int corners = NumCorners(*d.target);
  for (const Sample& s : d.samples) {
    ASSERT_EQ(s.views.size(), 2u) << s.id;
    for (const CameraView& v : s.views) {
      EXPECT_EQ(static_cast<int>(v.corners.size()), corners)
          << s.id << "/" << v.camera;
    }
  }
}

// Flags that change the cameras, the board, the robot or the cell but add
// no robot error: every camera's corners reproject through its own
// unknown at the recorded pose within the 0.3 px noise.
TEST_F(SimulateRigCli, EveryCameraReprojectsThroughItsOwnUnknownUnderEachFlag) {
  const std::vector<std::string> flag_sets = {
      "",
      "--setup=eye_to_hand",
      "--robot=panda",
      "--robot=positioner --setup=eye_to_hand",
      "--robot=scara",
      "--robot=none",
      "--distortion",
      "--camera_model=kannala_brandt",
      "--camera_model=double_sphere --fov_deg=150",
      "--fov_deg=70",
      "--board=charuco --board_cols=8 --board_rows=6",
      "--board=circles --square_mm=30",
      "--board=asymmetric_circles --board_cols=4 --board_rows=11",
      "--board_cols=7 --board_rows=5 --square_mm=30",
      "--camera_width=1280 --camera_height=1024 --focal_px=1000",
      "--camera_shift_mm=2,-1,3",
      "--baseline_mm=150 --cameras=2",
  };
  int n = 0;
  for (const std::string& flags : flag_sets) {
    SCOPED_TRACE(flags);
    const Dataset d =
        Simulate("sim" + std::to_string(n++), "--views=6 --seed=3 " + flags);
    ExpectTwoCameraRig(d, 6);
    if (::testing::Test::HasFatalFailure()) return;
    const RobotModel* robot =
        d.ground_truth->robot.has_value() ? &*d.ground_truth->robot : nullptr;
    std::vector<double> all;
    for (const Sample& s : d.samples) {
      for (int k = 0; k < 2; ++k) {
        const std::vector<double> r =
            Residuals(d, s, k, d.cameras[k].model, RecordedPose(s, robot));
        all.insert(all.end(), r.begin(), r.end());
      }
    }
    // |2-D N(0, 0.3^2 I)|: median 0.35 px; none beyond 6 sigma.
    EXPECT_NEAR(Median(all), 0.3 * std::sqrt(2.0 * std::log(2.0)), 0.05);
    EXPECT_LT(Max(all), 6.0 * 0.3);
  }
  // The baseline as asked.
  const Dataset wide = Simulate("wide", "--views=4 --baseline_mm=150");
  EXPECT_NEAR(CameraFromCamera(wide.ground_truth->cameras[0].second,
                               wide.ground_truth->cameras[1].second)
                  .translation.norm(),
              0.15, 1e-9);
}

// --bad_views=3: three samples whose recorded robot pose is wrong; both
// cameras' views of such a sample miss the recorded pose by pixels alike,
// every other sample's views fit it within the noise.
TEST_F(SimulateRigCli, BadViewsSpoilTheRecordedPoseOfThreeSamples) {
  for (const char* robot : {"paper", "none"}) {
    SCOPED_TRACE(robot);
    const Dataset d = Simulate(
        std::string("bad_") + robot,
        std::string("--views=10 --seed=4 --bad_views=3 --robot=") + robot);
    ExpectTwoCameraRig(d, 10);
    if (::testing::Test::HasFatalFailure()) return;
    const RobotModel* truth =
        d.ground_truth->robot.has_value() ? &*d.ground_truth->robot : nullptr;
    int bad = 0;
    for (const Sample& s : d.samples) {
      const double left = Median(
          Residuals(d, s, 0, d.cameras[0].model, RecordedPose(s, truth)));
      const double right = Median(
          Residuals(d, s, 1, d.cameras[1].model, RecordedPose(s, truth)));
      if (left > 5.0) {
        ++bad;
        EXPECT_GT(right, 5.0) << s.id;
      } else {
        EXPECT_LT(left, 1.0) << s.id;
        EXPECT_LT(right, 1.0) << s.id;
      }
    }
    EXPECT_EQ(bad, 3);
  }
}

// --joint_noise_deg: one joints vector per sample, its error seen by both
// cameras; without it the recorded joints are exact.
TEST_F(SimulateRigCli, JointNoiseMovesTheRecordedPoseOfEverySample) {
  for (const double noise_deg : {0.0, 0.05}) {
    SCOPED_TRACE(noise_deg);
    const Dataset d = Simulate(
        "joints" + std::to_string(noise_deg > 0.0),
        "--views=8 --seed=5 --pixel_noise=0 --joint_noise_deg=" +
            std::to_string(noise_deg));
    ExpectTwoCameraRig(d, 8);
    if (::testing::Test::HasFatalFailure()) return;
    for (const Sample& s : d.samples) {
      ASSERT_TRUE(s.joints.has_value());
      EXPECT_EQ(s.joints->size(), 6u);
      for (int k = 0; k < 2; ++k) {
        const double worst =
            Max(Residuals(d, s, k, d.cameras[k].model,
                          RecordedPose(s, &*d.ground_truth->robot)));
        if (noise_deg == 0.0) {
          EXPECT_LT(worst, 1e-6) << s.id;
        } else {
          // 0.05 deg on six joints of a ~0.5 m arm at 0.3 - 1 m: off by a
          // fraction of a pixel to a few, never exact.
          EXPECT_GT(worst, 1e-3) << s.id << "/" << k;
          EXPECT_LT(worst, 20.0) << s.id << "/" << k;
        }
      }
    }
  }
}

// --dh_noise: the views fit the true robot of the ground truth exactly and
// the nominal robot of the dataset only roughly.
TEST_F(SimulateRigCli, DhNoiseIsTheTrueRobotOfEveryCamera) {
  const Dataset d =
      Simulate("dh", "--views=6 --seed=6 --pixel_noise=0 --dh_noise=0.5,0.05");
  ExpectTwoCameraRig(d, 6);
  if (::testing::Test::HasFatalFailure()) return;
  ASSERT_TRUE(d.robot.has_value());
  double nominal = 0.0;
  for (const Sample& s : d.samples) {
    for (int k = 0; k < 2; ++k) {
      EXPECT_LT(Max(Residuals(d, s, k, d.cameras[k].model,
                              RecordedPose(s, &*d.ground_truth->robot))),
                1e-6);
      nominal = std::max(nominal, Max(Residuals(d, s, k, d.cameras[k].model,
                                                RecordedPose(s, &*d.robot))));
    }
  }
  EXPECT_GT(nominal, 0.05);
}

// --outliers: the asked share of all corners of both cameras lies
// --outlier_px off the truth.
TEST_F(SimulateRigCli, OutliersAreAShareOfBothCamerasCorners) {
  const Dataset d = Simulate(
      "outliers", "--views=8 --seed=7 --outliers=0.03 --outlier_px=25");
  ExpectTwoCameraRig(d, 8);
  if (::testing::Test::HasFatalFailure()) return;
  int off[2] = {0, 0};
  for (const Sample& s : d.samples) {
    for (int k = 0; k < 2; ++k) {
      for (double r : Residuals(d, s, k, d.cameras[k].model,
                                RecordedPose(s, &*d.ground_truth->robot))) {
        if (r > 10.0) {
          EXPECT_NEAR(r, 25.0, 3.0);
          ++off[k];
        }
      }
    }
  }
  EXPECT_EQ(off[0] + off[1], std::lround(0.03 * 8 * 2 * 54));
  EXPECT_GT(off[0], 0);
  EXPECT_GT(off[1], 0);
}

// --distortion: each camera's model is OpenCV with the mild distortion and
// its corners fit it, not the pinhole model.
TEST_F(SimulateRigCli, DistortionIsEachCamerasOwnModel) {
  const Dataset d = Simulate("dist", "--views=6 --seed=8 --pixel_noise=0 "
                                     "--distortion");
  ExpectTwoCameraRig(d, 6);
  if (::testing::Test::HasFatalFailure()) return;
  for (int k = 0; k < 2; ++k) {
    const CameraModel& model = d.cameras[k].model;
    EXPECT_EQ(model.model, CameraModelType::kOpenCv);
    ASSERT_EQ(model.distortion.size(), 5u);
    EXPECT_EQ(model.distortion[0], -0.12);
    CameraModel pinhole = model;
    pinhole.model = CameraModelType::kPinhole;
    pinhole.distortion.clear();
    double as_pinhole = 0.0;
    for (const Sample& s : d.samples) {
      const Rigid3d pose = RecordedPose(s, &*d.ground_truth->robot);
      EXPECT_LT(Max(Residuals(d, s, k, model, pose)), 1e-6);
      as_pinhole = std::max(as_pinhole, Max(Residuals(d, s, k, pinhole, pose)));
    }
    EXPECT_GT(as_pinhole, 5.0) << d.cameras[k].id;
  }
}

// --render on a rig with distortion and DH errors: an image per camera and
// sample; `handeye detect` finds in each the corners the true robot's pose
// projects through that camera (within 0.3 px, labelled either way round
// for the half-turn symmetric 9x6 board), not the nominal robot's.
TEST_F(SimulateRigCli, RendersEachCamerasViewOfTheTrueRobotPose) {
  const RunResult sim = Run(
      "simulate --cameras=2 --views=3 --seed=9 --render --distortion "
            "--dh_noise=1,0.1 --out=" + Path("sim"));
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_THAT(sim.out, HasSubstr("a rig of 2 cameras 100 mm apart"));
  Dataset truth;
  std::string error;
  ASSERT_TRUE(ReadDataset(Path("sim/dataset.yaml"), &truth, nullptr, &error))
      << error;
  for (const Sample& s : truth.samples) {
    ASSERT_EQ(s.views.size(), 2u);
    for (const CameraView& v : s.views) {
      EXPECT_EQ(v.image, "images/" + s.id + "_" + v.camera + ".png");
      EXPECT_TRUE(v.corners.empty());
      EXPECT_TRUE(std::filesystem::exists(Path("sim/" + v.image)));
    }
  }
  const RunResult det = Run(
      "detect --dataset=" + Path("sim/dataset.yaml") + " --out=" +
                Path("det"));
  ASSERT_EQ(det.exit_code, 0) << det.out << det.err;
  Dataset detected;
  ASSERT_TRUE(ReadDataset(Path("det/dataset.yaml"), &detected, nullptr,
                          &error))
      << error;
  ASSERT_EQ(detected.samples.size(), 3u);
  const std::vector<Eigen::Vector3d> points = CornersInTarget(*truth.target);
  const int n = static_cast<int>(points.size());
  for (const Sample& s : detected.samples) {
    for (int k = 0; k < 2; ++k) {
      ASSERT_EQ(s.views.at(k).corners.size(), 54u) << s.id << "/" << k;
      double best[2] = {0.0, 0.0};  // the true robot, the nominal one
      for (int which = 0; which < 2; ++which) {
        const RobotModel& robot =
            which == 0 ? *truth.ground_truth->robot : *truth.robot;
        const Rigid3d camera_from_target =
            CameraFromTarget(truth, k, ForwardKinematics(robot, *s.joints));
        double as_labelled = 0.0, turned = 0.0;
        for (const CornerObservation& c : s.views[k].corners) {
          Eigen::Vector2d a, b;
          ASSERT_TRUE(Project(truth.cameras[k].model,
                              camera_from_target * points[c.id], &a));
          ASSERT_TRUE(Project(truth.cameras[k].model,
                              camera_from_target * points[n - 1 - c.id], &b));
          as_labelled = std::max(as_labelled, (c.uv - a).norm());
          turned = std::max(turned, (c.uv - b).norm());
        }
        best[which] = std::min(as_labelled, turned);
      }
      EXPECT_LT(best[0], 0.3) << s.id << "/" << k;
      EXPECT_GT(best[1], 1.0) << s.id << "/" << k;
    }
  }
}

// calibrate on a simulated rig with bad views finishes, sets aside exactly
// both views of each sample whose recorded pose misses the truth, and
// recovers each camera's unknown.
TEST_F(SimulateRigCli, CalibrateOnARigWithBadViewsSetsThemAside) {
  const Dataset d =
      Simulate("sim", "--views=12 --seed=3 --bad_views=2");
  ExpectTwoCameraRig(d, 12);
  if (::testing::Test::HasFatalFailure()) return;
  std::set<std::string> bad;
  for (const Sample& s : d.samples) {
    for (int k = 0; k < 2; ++k) {
      if (Median(Residuals(d, s, k, d.cameras[k].model,
                           RecordedPose(s, &*d.ground_truth->robot))) > 5.0) {
        bad.insert(s.id + "/" + d.cameras[k].id);
      }
    }
  }
  ASSERT_EQ(bad.size(), 4u);  // two samples, both cameras
  const RunResult cal = Run(
      "calibrate --dataset=" + Path("sim/dataset.yaml") + " --out=" +
                Path("cal"));
  ASSERT_TRUE(cal.exit_code == 0 || cal.exit_code == 4)
      << cal.out << cal.err;
  const YAML::Node result = YAML::Load(ReadAll(Path("cal/result.yaml")));
  std::set<std::string> rejected;
  for (const YAML::Node& row : result["residuals"]["samples"]) {
    if (row["status"].as<std::string>() != "used") {
      rejected.insert(row["id"].as<std::string>());
    }
  }
  EXPECT_EQ(rejected, bad);
  for (int k = 0; k < 2; ++k) {
    const std::string name = "flange_from_" + d.cameras[k].id;
    const YAML::Node node = result["refined"][name];
    ASSERT_TRUE(node.IsDefined()) << name;
    const std::vector<double> q = node["q_wxyz"].as<std::vector<double>>();
    const std::vector<double> t = node["t"].as<std::vector<double>>();
    const Rigid3d estimate(
        Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized(),
        Eigen::Vector3d(t[0], t[1], t[2]));
    const Rigid3d& expected = d.ground_truth->cameras[k].second;
    // The std of 10 clean samples is ~0.02 mm and ~0.004 deg.
    EXPECT_LT((estimate.translation - expected.translation).norm(), 0.3e-3)
        << name;
    EXPECT_LT(RotationDistance(estimate.RotationMatrix(),
                               expected.RotationMatrix()),
              0.05 * M_PI / 180.0)
        << name;
  }
}

// Rig options the scene refuses, with exit code 2.
TEST_F(SimulateRigCli, RefusesAnUnusableRig) {
  RunResult r = Run("simulate --cameras=2 --views=2 --out=" +
                                     Path("few"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("a rig needs at least 3 views"));
  r = Run("simulate --cameras=2 --baseline_mm=0 --out=" +
                           Path("zero"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("baseline"));
}

}  // namespace
}  // namespace handeye
