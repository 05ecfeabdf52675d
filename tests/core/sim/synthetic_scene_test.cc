#include "core/sim/synthetic_scene.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "core/axyb_mapping.h"
#include "core/dataset.h"
#include "core/kinematics.h"
#include "core/rotation.h"
#include "core/target.h"
#include "tests/test_util.h"
#include "tests/core/sim/scene_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using testing::Rigid3Near;

constexpr double kDeg = M_PI / 180.0;
using testing::ChainCameraFromTarget;
using testing::MakeScene;
using testing::ResidualCoordinates;
using testing::Mean;
using testing::Scene;
using testing::StdDev;

TEST(SceneRandom, UniformAndGaussianMoments) {
  SceneRandom rng(7);
  std::vector<double> u, g;
  for (int i = 0; i < 20000; ++i) {
    u.push_back(rng.Uniform());
    g.push_back(rng.Gaussian(2.0));
  }
  EXPECT_GE(*std::min_element(u.begin(), u.end()), 0.0);
  EXPECT_LT(*std::max_element(u.begin(), u.end()), 1.0);
  EXPECT_NEAR(Mean(u), 0.5, 0.01);
  EXPECT_NEAR(Mean(g), 0.0, 0.05);
  EXPECT_NEAR(StdDev(g), 2.0, 0.05);
  for (int i = 0; i < 1000; ++i) EXPECT_LT(rng.UniformInt(3), 3u);
  // The same seed, the same stream.
  SceneRandom a(11), b(11);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.Gaussian(1.0), b.Gaussian(1.0));
}

TEST(SceneOptions, DefaultsAreValidAndBadValuesNamed) {
  std::string error;
  EXPECT_TRUE(SceneOptions().IsValid(&error)) << error;
  SceneOptions o;
  o.views = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("views"));
  o = SceneOptions();
  o.min_distance = 1.0;
  o.max_distance = 0.5;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("min_distance"));
  o = SceneOptions();
  o.outlier_fraction = 1.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("outlier_fraction"));
  o = SceneOptions();
  o.bad_views = 21;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("bad_views"));
  o = SceneOptions();
  o.home_joints = {0.0, 0.0};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("home_joints"));

  Dataset dataset;
  o = SceneOptions();
  o.pixel_noise = -1.0;
  EXPECT_FALSE(SynthesizeScene(o, &dataset, nullptr, &error));
  EXPECT_THAT(error, HasSubstr("pixel_noise"));
}

TEST(SynthesizeScene, DeterministicForASeed) {
  SceneOptions options;
  options.joint_noise = 1e-3;
  options.dh_noise_length = 1e-3;
  options.dh_noise_angle = 1e-3;
  options.outlier_fraction = 0.05;
  options.bad_views = 2;
  const Scene a = MakeScene(options);
  const Scene b = MakeScene(options);
  ASSERT_EQ(a.dataset.samples.size(), b.dataset.samples.size());
  EXPECT_EQ(a.truth.attempts, b.truth.attempts);
  for (size_t v = 0; v < a.dataset.samples.size(); ++v) {
    const Sample& sa = a.dataset.samples[v];
    const Sample& sb = b.dataset.samples[v];
    EXPECT_EQ(sa.id, sb.id);
    EXPECT_EQ(*sa.joints, *sb.joints);
    ASSERT_EQ(sa.corners.size(), sb.corners.size());
    for (size_t k = 0; k < sa.corners.size(); ++k) {
      EXPECT_EQ(sa.corners[k].id, sb.corners[k].id);
      EXPECT_EQ(sa.corners[k].uv, sb.corners[k].uv);
    }
    EXPECT_EQ(a.truth.views[v].outlier_ids, b.truth.views[v].outlier_ids);
    EXPECT_EQ(a.truth.views[v].bad, b.truth.views[v].bad);
  }
  EXPECT_EQ(a.truth.dh_offsets, b.truth.dh_offsets);

  options.seed = 2;
  const Scene c = MakeScene(options);
  EXPECT_NE(*a.dataset.samples[0].joints, *c.dataset.samples[0].joints);
  EXPECT_NE(a.dataset.samples[0].corners[0].uv,
            c.dataset.samples[0].corners[0].uv);
  EXPECT_NE(a.truth.dh_offsets, c.truth.dh_offsets);
}

// The dataset's shape: ids, camera, target, robot, ground truth.
TEST(SynthesizeScene, FillsTheDataset) {
  SceneOptions options;
  options.views = 12;
  const Scene scene = MakeScene(options);
  const Dataset& d = scene.dataset;
  EXPECT_EQ(d.setup, handeye::Setup::kEyeInHand);
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_EQ(d.camera->width, 1600);
  EXPECT_EQ(d.camera->fx, 1400.0);
  EXPECT_EQ(d.camera->cx, 799.5);
  EXPECT_EQ(d.camera->model, CameraModelType::kPinhole);
  ASSERT_TRUE(d.target.has_value());
  EXPECT_EQ(NumCorners(*d.target), 54);
  ASSERT_TRUE(d.robot.has_value());
  EXPECT_EQ(d.robot->name, "paper");
  ASSERT_EQ(d.samples.size(), 12u);
  EXPECT_EQ(d.samples[0].id, "001");
  EXPECT_EQ(d.samples[11].id, "012");
  for (const Sample& s : d.samples) {
    EXPECT_TRUE(s.joints.has_value());
    EXPECT_FALSE(s.base_from_flange.has_value());
    EXPECT_EQ(s.joints->size(), 6u);
  }
  ASSERT_TRUE(d.ground_truth.has_value());
  EXPECT_THAT(d.ground_truth->robot_side,
              Rigid3Near(scene.truth.robot_side, 0.0, 0.0));
  EXPECT_THAT(d.ground_truth->world_side,
              Rigid3Near(scene.truth.world_side, 0.0, 0.0));
  EXPECT_EQ(*d.ground_truth->pixel_noise, 0.3);
  ASSERT_TRUE(d.ground_truth->robot.has_value());
  ASSERT_TRUE(d.ground_truth->camera.has_value());
  // X is the promised ~0.1 m with a rotation of tens of degrees.
  EXPECT_NEAR(scene.truth.robot_side.translation.norm(), 0.1, 0.02);
  EXPECT_GT(RotationAngle(scene.truth.robot_side.rotation), 20.0 * kDeg);
  // Without joint noise the reported joints are the true ones, and with no
  // DH noise the nominal FK of the sample is the truth.
  for (size_t v = 0; v < d.samples.size(); ++v) {
    EXPECT_EQ(*d.samples[v].joints, scene.truth.views[v].true_joints);
    Rigid3d base_from_flange;
    ASSERT_TRUE(SampleBaseFromFlange(d, d.samples[v], &base_from_flange));
    EXPECT_THAT(
        base_from_flange,
        Rigid3Near(scene.truth.views[v].base_from_flange, 1e-12, 1e-12));
  }
}

void ExpectViewsVisibleAndConsistent(const Scene& scene,
                                     const SceneOptions& options) {
  const CameraModel& camera = *scene.dataset.camera;
  const std::vector<Eigen::Vector3d> corners =
      CornersInTarget(*scene.dataset.target);
  const Eigen::Vector3d centre(0.1, 0.0625, 0.0);  // 9 x 6, 25 mm
  ASSERT_EQ(static_cast<int>(scene.truth.views.size()), options.views);
  for (int v = 0; v < options.views; ++v) {
    const SceneView& view = scene.truth.views[v];
    const Sample& sample = scene.dataset.samples[v];
    EXPECT_EQ(view.id, sample.id);
    // The truth is one consistent chain.
    EXPECT_THAT(
        view.base_from_flange,
        Rigid3Near(ForwardKinematics(scene.truth.robot, view.true_joints),
                   1e-12,
                   1e-12));
    EXPECT_THAT(view.camera_from_target,
                Rigid3Near(ChainCameraFromTarget(scene, v), 1e-12, 1e-12));
    // The whole board, in front, within range and angle.
    EXPECT_EQ(sample.corners.size(), corners.size());
    const double distance = (view.camera_from_target * centre).norm();
    EXPECT_GE(distance, 0.3);
    EXPECT_LE(distance, 1.0);
    const Eigen::Vector3d camera_in_target =
        view.camera_from_target.Inverse().translation - centre;
    EXPECT_LT(camera_in_target.z(), 0.0);
    EXPECT_LE(
        std::atan2(camera_in_target.head<2>().norm(), -camera_in_target.z()),
        options.max_view_angle + 1e-12);
    for (size_t k = 0; k < corners.size(); ++k) {
      EXPECT_EQ(sample.corners[k].id, static_cast<int>(k));
      Eigen::Vector2d uv;
      ASSERT_TRUE(Project(camera, view.camera_from_target * corners[k], &uv));
      EXPECT_GE(uv.x(), options.image_margin);
      EXPECT_LE(uv.x(), camera.width - 1 - options.image_margin);
      EXPECT_GE(uv.y(), options.image_margin);
      EXPECT_LE(uv.y(), camera.height - 1 - options.image_margin);
    }
  }
}

TEST(SynthesizeScene, EveryViewSeesTheWholeBoardInRange) {
  SceneOptions options;
  options.views = 30;
  const Scene scene = MakeScene(options);
  ExpectViewsVisibleAndConsistent(scene, options);
  // The spread of distances uses most of the range.
  double lo = 1e9, hi = 0.0;
  for (const SceneView& view : scene.truth.views) {
    const double distance =
        (view.camera_from_target * Eigen::Vector3d(0.1, 0.0625, 0)).norm();
    lo = std::min(lo, distance);
    hi = std::max(hi, distance);
  }
  EXPECT_LT(lo, 0.45);
  EXPECT_GT(hi, 0.85);
  // A sensible share of the candidates is accepted.
  EXPECT_LT(scene.truth.attempts, 4 * options.views);
}

TEST(SynthesizeScene, EyeToHand) {
  SceneOptions options;
  options.setup = handeye::Setup::kEyeToHand;
  options.views = 25;
  options.distortion = true;
  const Scene scene = MakeScene(options);
  EXPECT_EQ(scene.dataset.setup, handeye::Setup::kEyeToHand);
  EXPECT_EQ(scene.dataset.camera->model, CameraModelType::kOpenCv);
  EXPECT_EQ(scene.dataset.camera->distortion, DefaultSceneDistortion());
  ExpectViewsVisibleAndConsistent(scene, options);
  // The board is ~5 cm off the flange; the camera is fixed in the cell.
  const Rigid3d& flange_from_target = scene.truth.robot_side;
  EXPECT_LT((flange_from_target * Eigen::Vector3d(0.1, 0.0625, 0)).norm(), 0.1);
  const std::vector<double> residuals = ResidualCoordinates(scene, false);
  EXPECT_NEAR(StdDev(residuals), 0.3, 0.03);
}

// The rotations between views, as AX = YB needs them: spread over tens of
// degrees about every axis (the smallest principal RMS of the relative
// rotation vectors).
TEST(SynthesizeScene, RelativeRotationsAreWellSpread) {
  for (handeye::Setup setup :
       {handeye::Setup::kEyeInHand, handeye::Setup::kEyeToHand}) {
    SceneOptions options;
    options.setup = setup;
    const Scene scene = MakeScene(options);
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    int pairs = 0;
    const auto& views = scene.truth.views;
    for (size_t i = 0; i < views.size(); ++i) {
      for (size_t j = i + 1; j < views.size(); ++j) {
        const Eigen::Vector3d w = LogSO3(
            (views[i].base_from_flange.Inverse() * views[j].base_from_flange)
                .RotationMatrix());
        scatter += w * w.transpose();
        ++pairs;
      }
    }
    const Eigen::Vector3d rms =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter / pairs)
            .eigenvalues()
            .cwiseSqrt();
    EXPECT_GT(rms.minCoeff(), 15.0 * kDeg) << SetupName(setup);
  }
}

}  // namespace
}  // namespace handeye
