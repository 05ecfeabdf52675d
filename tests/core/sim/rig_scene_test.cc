// SynthesizeScene with a camera rig (options.cameras > 1): each camera's
// corners against the projection through that camera's own ground-truth
// unknown, the robot's report (bad views, joint noise, DH errors) once per
// sample, every robot and the per-camera models, outliers per camera's
// corner, and the fixed preset of core/sim/synthetic_rig.h.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/dataset.h"
#include "core/kinematics.h"
#include "core/rig.h"
#include "core/rotation.h"
#include "core/sim/synthetic_rig.h"
#include "core/sim/synthetic_scene.h"
#include "core/target.h"
#include "tests/stat_windows.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Rig {
  Dataset dataset;
  SceneTruth truth;
};

Rig MakeRig(const SceneOptions& options) {
  Rig rig;
  std::string error;
  EXPECT_TRUE(SynthesizeScene(options, &rig.dataset, &rig.truth, &error))
      << error;
  return rig;
}

SceneOptions TwoCameras(Setup setup = Setup::kEyeInHand) {
  SceneOptions options;
  options.setup = setup;
  options.cameras = 2;
  options.views = 12;
  options.seed = 9;
  return options;
}

// camera_from_target of camera k at a robot pose, from the file's ground
// truth alone: its own unknown and the shared one (core/rig.h).
Rigid3d CameraFromTarget(const Dataset& d, int k,
                         const Rigid3d& base_from_flange) {
  const GroundTruth& gt = *d.ground_truth;
  const Rigid3d& own = gt.cameras.at(k).second;
  if (d.setup == Setup::kEyeInHand) {
    return own.Inverse() * base_from_flange.Inverse() * gt.world_side;
  }
  return own.Inverse() * base_from_flange * gt.robot_side;
}

// The corner residuals |observed - projected| of a view through `model`
// with the target at camera_from_target.
std::vector<double> Residuals(const CameraView& view, const CameraModel& model,
                              const std::vector<Eigen::Vector3d>& corners,
                              const Rigid3d& camera_from_target) {
  std::vector<double> out;
  for (const CornerObservation& c : view.corners) {
    Eigen::Vector2d uv;
    EXPECT_TRUE(Project(model, camera_from_target * corners.at(c.id), &uv));
    out.push_back((c.uv - uv).norm());
  }
  return out;
}

double Max(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// The pose of a sample's recorded joints through the true robot: the true
// pose when the recorded joints are the true ones.
Rigid3d RecordedJointsPose(const Dataset& d, const Sample& s) {
  return ForwardKinematics(*d.ground_truth->robot, *s.joints);
}

// The rig's frames in the file: cameras, views, per-camera unknowns named
// by id, the camera-to-camera baseline, and the shared unknown.
TEST(RigScene, ListsEveryCameraWithItsOwnUnknownAndViews) {
  for (handeye::Setup setup :
       {handeye::Setup::kEyeInHand, handeye::Setup::kEyeToHand}) {
    SCOPED_TRACE(SetupName(setup));
    SceneOptions options = TwoCameras(setup);
    options.baseline = 0.12;
    const Rig rig = MakeRig(options);
    const Dataset& d = rig.dataset;
    EXPECT_TRUE(IsRig(d));
    EXPECT_FALSE(d.camera.has_value());
    ASSERT_EQ(d.cameras.size(), 2u);
    EXPECT_EQ(d.cameras[0].id, "left");
    EXPECT_EQ(d.cameras[1].id, "right");
    std::string error;
    EXPECT_TRUE(ValidateRig(d, &error)) << error;
    ASSERT_EQ(d.samples.size(), 12u);
    for (const Sample& s : d.samples) {
      ASSERT_EQ(s.views.size(), 2u);
      EXPECT_TRUE(s.corners.empty());
      EXPECT_EQ(s.views[0].camera, "left");
      EXPECT_EQ(s.views[1].camera, "right");
      EXPECT_EQ(s.views[0].corners.size(), 54u);
      EXPECT_EQ(s.views[1].corners.size(), 54u);
    }
    const GroundTruth& gt = *d.ground_truth;
    ASSERT_EQ(gt.cameras.size(), 2u);
    EXPECT_EQ(gt.cameras[0].first, "left");
    EXPECT_EQ(gt.cameras[1].first, "right");
    const Rigid3d left_from_right =
        CameraFromCamera(gt.cameras[0].second, gt.cameras[1].second);
    EXPECT_NEAR(left_from_right.translation.norm(), 0.12, 1e-12);
    EXPECT_NEAR(left_from_right.translation.x(), 0.12, 1e-12);
    // The right camera turned towards the left one's line of sight.
    EXPECT_GT(RotationAngle(left_from_right.rotation), 0.05);
    // Camera 0's unknown is the single-camera field of its side.
    const Rigid3d& camera0 =
        setup == handeye::Setup::kEyeInHand ? gt.robot_side : gt.world_side;
    EXPECT_THAT(camera0, testing::Rigid3Near(gt.cameras[0].second, 0.0, 0.0));
  }
}

// Each camera's corners reproject through its own unknown at the ground
// truth within the pixel noise, and not through the other camera's.
TEST(RigScene, EachCameraReprojectsThroughItsOwnUnknown) {
  for (handeye::Setup setup :
       {handeye::Setup::kEyeInHand, handeye::Setup::kEyeToHand}) {
    SCOPED_TRACE(SetupName(setup));
    SceneOptions options = TwoCameras(setup);
    options.pixel_noise = 0.3;
    const Rig rig = MakeRig(options);
    const Dataset& d = rig.dataset;
    const std::vector<Eigen::Vector3d> corners = CornersInTarget(*d.target);
    std::vector<double> own;
    double swapped_min = 1e9;
    for (const Sample& s : d.samples) {
      const Rigid3d pose = RecordedJointsPose(d, s);
      for (int k = 0; k < 2; ++k) {
        const std::vector<double> r = Residuals(
            s.views[k], d.cameras[k].model, corners, CameraFromTarget(d, k, pose));
        own.insert(own.end(), r.begin(), r.end());
        swapped_min = std::min(
            swapped_min, Median(Residuals(s.views[k], d.cameras[k].model,
                                          corners,
                                          CameraFromTarget(d, 1 - k, pose))));
      }
    }
    // |2-D N(0, 0.3^2 I)|: median 0.3 sqrt(2 ln 2) = 0.35 px.
    EXPECT_NEAR(Median(own), 0.3 * std::sqrt(2.0 * std::log(2.0)), 0.03);
    EXPECT_LT(Max(own), 6.0 * 0.3);
    // The cameras look at one point at the home distance: the other
    // camera's unknown still misses by pixels, not fractions of one.
    EXPECT_GT(swapped_min, 4.0);
  }
}

// A bad view of a rig is a spoiled robot pose of a sample: one joint of
// the recorded joints off by 5-10 deg, every camera's view of that sample
// projecting with the true pose; the other samples' joints are the true
// ones.
TEST(RigScene, BadViewSpoilsTheRecordedPoseOfTheWholeSample) {
  SceneOptions options = TwoCameras();
  options.bad_views = 3;
  options.pixel_noise = 0.2;
  const Rig rig = MakeRig(options);
  const Dataset& d = rig.dataset;
  const std::vector<Eigen::Vector3d> corners = CornersInTarget(*d.target);
  int bad = 0;
  for (size_t i = 0; i < d.samples.size(); ++i) {
    const Sample& s = d.samples[i];
    const std::vector<double>& truth = rig.truth.views[i].true_joints;
    const Rigid3d true_pose = ForwardKinematics(*d.ground_truth->robot, truth);
    int off = 0;
    for (size_t j = 0; j < truth.size(); ++j) {
      const double delta = (*s.joints)[j] - truth[j];
      if (delta == 0.0) continue;
      ++off;
      EXPECT_GE(std::abs(delta), 5.0 * kDeg - 1e-12) << s.id;
      EXPECT_LE(std::abs(delta), 10.0 * kDeg + 1e-12) << s.id;
    }
    EXPECT_LE(off, 1) << s.id;
    bad += off;
    for (int k = 0; k < 2; ++k) {
      EXPECT_LT(Max(Residuals(s.views[k], d.cameras[k].model, corners,
                              CameraFromTarget(d, k, true_pose))),
                6.0 * 0.2)
          << s.id << " camera " << k;
      // The recorded pose of a bad sample misses the board in both views.
      const double recorded =
          Median(Residuals(s.views[k], d.cameras[k].model, corners,
                           CameraFromTarget(d, k, RecordedJointsPose(d, s))));
      if (off == 1) {
        EXPECT_GT(recorded, 5.0) << s.id << " camera " << k;
      } else {
        EXPECT_LT(recorded, 1.0) << s.id << " camera " << k;
      }
    }
  }
  EXPECT_EQ(bad, 3);
}

// Joint noise once per sample: one joints vector per sample whose errors
// against the truth have the asked spread over samples x joints; every
// camera's view of a sample sees the one true pose.
TEST(RigScene, JointNoiseIsDrawnOncePerSample) {
  SceneOptions options = TwoCameras();
  options.views = 40;
  options.joint_noise = 0.05 * kDeg;
  options.pixel_noise = 0.0;
  const Rig rig = MakeRig(options);
  const Dataset& d = rig.dataset;
  const std::vector<Eigen::Vector3d> corners = CornersInTarget(*d.target);
  std::vector<double> errors;
  for (size_t i = 0; i < d.samples.size(); ++i) {
    const Sample& s = d.samples[i];
    const std::vector<double>& truth = rig.truth.views[i].true_joints;
    ASSERT_EQ(s.joints->size(), truth.size());
    for (size_t j = 0; j < truth.size(); ++j) {
      errors.push_back((*s.joints)[j] - truth[j]);
    }
    const Rigid3d true_pose = ForwardKinematics(*d.ground_truth->robot, truth);
    for (int k = 0; k < 2; ++k) {
      EXPECT_LT(Max(Residuals(s.views[k], d.cameras[k].model, corners,
                              CameraFromTarget(d, k, true_pose))),
                1e-6);
    }
  }
  ASSERT_EQ(errors.size(), 40u * 6u);  // samples x joints, not x cameras
  double sum = 0.0;
  for (double e : errors) sum += e * e;
  const double rms = std::sqrt(sum / errors.size());
  // chi-square with 240 dof: rms / sigma within about +-15 %.
  EXPECT_NEAR(rms / options.joint_noise, 1.0, 0.15);
}

// DH errors: the true robot differs from the nominal one; the views
// reproject exactly through the true robot and not through the nominal.
TEST(RigScene, DhErrorsArePerRobotNotPerView) {
  SceneOptions options = TwoCameras();
  options.dh_noise_length = 0.5e-3;
  options.dh_noise_angle = 0.05 * kDeg;
  options.pixel_noise = 0.0;
  const Rig rig = MakeRig(options);
  const Dataset& d = rig.dataset;
  ASSERT_TRUE(d.robot.has_value());
  ASSERT_TRUE(d.ground_truth->robot.has_value());
  const std::vector<Eigen::Vector3d> corners = CornersInTarget(*d.target);
  double nominal_min = 1e9;
  for (const Sample& s : d.samples) {
    for (int k = 0; k < 2; ++k) {
      EXPECT_LT(Max(Residuals(s.views[k], d.cameras[k].model, corners,
                              CameraFromTarget(d, k, RecordedJointsPose(d, s)))),
                1e-6);
      nominal_min = std::min(
          nominal_min,
          Max(Residuals(s.views[k], d.cameras[k].model, corners,
                        CameraFromTarget(d, k,
                                         ForwardKinematics(*d.robot,
                                                           *s.joints)))));
    }
  }
  EXPECT_GT(nominal_min, 0.05);
}

// Every built-in robot drives a rig: panda's seven joints, the
// positioner's two (eye_to_hand), the SCARA; pose-only samples with pose
// noise likewise.
TEST(RigScene, EveryRobotDrivesARig) {
  struct Case {
    const char* robot;
    handeye::Setup setup;
  };
  for (const Case& c : {Case{"paper", handeye::Setup::kEyeToHand},
                        Case{"panda", handeye::Setup::kEyeInHand},
                        Case{"positioner", handeye::Setup::kEyeToHand},
                        Case{"scara", handeye::Setup::kEyeInHand}}) {
    SCOPED_TRACE(c.robot);
    SceneOptions options = TwoCameras(c.setup);
    ASSERT_TRUE(BuiltinRobot(c.robot, &options.robot));
    options.pixel_noise = 0.0;
    const Rig rig = MakeRig(options);
    const Dataset& d = rig.dataset;
    ASSERT_EQ(d.samples.size(), 12u);
    EXPECT_EQ(d.robot->name, c.robot);
    const std::vector<Eigen::Vector3d> corners = CornersInTarget(*d.target);
    for (const Sample& s : d.samples) {
      EXPECT_EQ(s.joints->size(),
                static_cast<size_t>(options.robot.NumJoints()));
      for (int k = 0; k < 2; ++k) {
        EXPECT_LT(Max(Residuals(s.views[k], d.cameras[k].model, corners,
                                CameraFromTarget(d, k, RecordedJointsPose(d, s)))),
                  1e-6);
      }
    }
  }
  SceneOptions options = TwoCameras();
  options.use_joints = false;
  options.pose_noise_rotation = 0.1 * kDeg;
  options.pose_noise_translation = 0.5e-3;
  const Rig rig = MakeRig(options);
  EXPECT_FALSE(rig.dataset.robot.has_value());
  std::vector<double> rotation;
  for (size_t i = 0; i < rig.dataset.samples.size(); ++i) {
    const Sample& s = rig.dataset.samples[i];
    ASSERT_TRUE(s.base_from_flange.has_value());
    EXPECT_FALSE(s.joints.has_value());
    rotation.push_back(RotationAngle(
        (s.base_from_flange->rotation.inverse() *
         rig.truth.views[i].base_from_flange.rotation)));
  }
  // |N(0, (0.1 deg)^2 I_3)|: mean 0.16 deg; not zero, not degrees.
  const double mean =
      std::accumulate(rotation.begin(), rotation.end(), 0.0) / rotation.size();
  EXPECT_GT(mean, 0.08 * kDeg);
  EXPECT_LT(mean, 0.3 * kDeg);
}

// With `distortion` every camera of the rig carries the OpenCV model with
// the default distortion, and its corners reproject through it (not
// through the pinhole model).
TEST(RigScene, DistortionIsEachCamerasModel) {
  SceneOptions options = TwoCameras();
  options.distortion = true;
  options.pixel_noise = 0.0;
  const Rig rig = MakeRig(options);
  const Dataset& d = rig.dataset;
  const std::vector<Eigen::Vector3d> corners = CornersInTarget(*d.target);
  for (int k = 0; k < 2; ++k) {
    const CameraModel& model = d.cameras[k].model;
    EXPECT_EQ(model.model, CameraModelType::kOpenCv);
    EXPECT_EQ(model.distortion, std::vector<double>(
                                    {-0.12, 0.05, 4e-4, -3e-4, 0.0}));
    CameraModel pinhole = model;
    pinhole.model = CameraModelType::kPinhole;
    pinhole.distortion.clear();
    double pinhole_max = 0.0;
    for (const Sample& s : d.samples) {
      const Rigid3d camera_from_target =
          CameraFromTarget(d, k, RecordedJointsPose(d, s));
      EXPECT_LT(Max(Residuals(s.views[k], model, corners, camera_from_target)),
                1e-6);
      pinhole_max = std::max(
          pinhole_max,
          Max(Residuals(s.views[k], pinhole, corners, camera_from_target)));
    }
    EXPECT_GT(pinhole_max, 5.0) << "camera " << k;
  }
}

// Outliers: an exact share of all corners of all cameras, found by their
// residual against the ground truth, in both cameras.
TEST(RigScene, OutliersAreAShareOfEveryCamerasCorners) {
  SceneOptions options = TwoCameras();
  options.outlier_fraction = 0.05;
  options.outlier_px = 20.0;
  options.pixel_noise = 0.2;
  const Rig rig = MakeRig(options);
  const Dataset& d = rig.dataset;
  const std::vector<Eigen::Vector3d> corners = CornersInTarget(*d.target);
  int per_camera[2] = {0, 0};
  for (const Sample& s : d.samples) {
    for (int k = 0; k < 2; ++k) {
      for (double r : Residuals(s.views[k], d.cameras[k].model, corners,
                                CameraFromTarget(d, k, RecordedJointsPose(d, s)))) {
        if (r > 10.0) {
          EXPECT_NEAR(r, 20.0, 6.0 * 0.2 * std::sqrt(2.0));
          ++per_camera[k];
        }
      }
    }
  }
  const int total = 12 * 2 * 54;
  EXPECT_EQ(per_camera[0] + per_camera[1], std::lround(0.05 * total));
  EXPECT_EQ(rig.truth.num_outliers, std::lround(0.05 * total));
  EXPECT_GT(per_camera[0], 0);
  EXPECT_GT(per_camera[1], 0);
}

// The rig's options are checked; a rig that cannot see the board says so.
TEST(RigScene, RefusesBadRigOptions) {
  std::string error;
  SceneOptions options = TwoCameras();
  options.cameras = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("cameras"));
  options = TwoCameras();
  options.baseline = 0.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("baseline"));
  options = TwoCameras();
  options.views = 2;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("views"));
  // Cameras a metre apart never both see a board at 0.3 - 1 m whole.
  options = TwoCameras();
  options.baseline = 1.0;
  options.max_attempts_per_view = 5;
  Dataset dataset;
  EXPECT_FALSE(SynthesizeScene(options, &dataset, nullptr, &error));
  EXPECT_THAT(error, ::testing::HasSubstr("every one of the 2 cameras"));
  EXPECT_TRUE(dataset.samples.empty());
}

// The preset of the rig tests: its cameras, board and exact poses, and the
// noise redrawn on one geometry by noise_seed.
TEST(RigPreset, RedrawsTheNoiseOnOneGeometry) {
  RigSceneOptions o;
  o.num_cameras = 3;
  o.num_views = 6;
  o.geometry_seed = 4;
  o.noise_seed = 5;
  const Dataset a = MakeRigScene(o);
  o.noise_seed = 6;
  const Dataset b = MakeRigScene(o);
  ASSERT_EQ(a.samples.size(), 6u);
  ASSERT_EQ(b.samples.size(), 6u);
  ASSERT_EQ(a.cameras.size(), 3u);
  EXPECT_EQ(a.cameras[2].id, "cam2");
  EXPECT_EQ(a.cameras[0].model.width, 1280);
  EXPECT_EQ(a.cameras[0].model.fx, 1000.0);
  EXPECT_EQ(a.target->square, 0.04);
  EXPECT_FALSE(a.robot.has_value());
  // The first robot pose is the paper robot's home.
  EXPECT_THAT(*a.samples[0].base_from_flange,
              testing::Rigid3Near(
                  ForwardKinematics(PaperRobot(),
                                    DefaultHomeJoints(handeye::Setup::kEyeInHand)),
                  1e-12, 1e-12));
  const std::vector<Eigen::Vector3d> corners = CornersInTarget(*a.target);
  std::vector<double> residuals;
  for (size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_THAT(*a.samples[i].base_from_flange,
                testing::Rigid3Near(*b.samples[i].base_from_flange, 0.0, 0.0));
    EXPECT_NE(a.samples[i].views[0].corners[0].uv,
              b.samples[i].views[0].corners[0].uv);
    for (int k = 0; k < 3; ++k) {
      const std::vector<double> r =
          Residuals(a.samples[i].views[k], a.cameras[k].model, corners,
                    CameraFromTarget(a, k, *a.samples[i].base_from_flange));
      residuals.insert(residuals.end(), r.begin(), r.end());
    }
  }
  EXPECT_LT(Max(residuals), 6.0 * o.pixel_noise);
  EXPECT_GT(Median(residuals), 0.5 * o.pixel_noise);
}

}  // namespace
}  // namespace handeye
