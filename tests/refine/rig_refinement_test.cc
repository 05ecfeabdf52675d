// The joint refinement of a camera rig (refine/rig_refinement.h) against
// an independent Cramer-Rao bound (a numeric Jacobian of the projections
// here), its covariance by NEES, the camera-to-camera Jacobian against
// finite differences, and the gain of the shared unknown over one camera.
//
// Trials: HANDEYE_LONG_TESTS=1 runs 60 per case; the default suite runs 16
// (8 under the sanitizer). Windows are sized to the trials run
// (tests/stat_windows.h); the long run also checks the fixed
// bounds (RMSE within 1.1x the bound, mean NEES within [0.8, 1.2] of 18).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/pose_error.h"
#include "core/rig.h"
#include "core/sim/synthetic_rig.h"
#include "refine/rig_refinement.h"
#include "tests/refine/refine_test_util.h"
#include "tests/stat_windows.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using testing::LongTests;
using testing::MeanChiSquareWindow;
using testing::UnderSanitizer;

constexpr double kPixelSigma = 0.3;

int Trials() { return LongTests() ? 60 : (UnderSanitizer() ? 8 : 16); }

Rigid3d RightPerturbed(const Rigid3d& pose,
                       const Eigen::Matrix<double, 6, 1>& d) {
  return Rigid3d::FromRotationTranslation(
      pose.RotationMatrix() * ExpSO3(d.head<3>()),
      pose.translation + d.tail<3>());
}

struct Truth {
  std::vector<Rigid3d> cameras;
  Rigid3d shared;
};

Truth TruthOf(const Dataset& d) {
  Truth t;
  for (const auto& [id, pose] : d.ground_truth->cameras) {
    t.cameras.push_back(pose);
  }
  t.shared = d.setup == Setup::kEyeInHand ? d.ground_truth->world_side
                                          : d.ground_truth->robot_side;
  return t;
}

// The stacked parameters' tangent error [camera 0, ..., shared].
Eigen::VectorXd Error(const RigRefineResult& r, const Truth& t) {
  const int n = static_cast<int>(t.cameras.size());
  Eigen::VectorXd e(6 * (n + 1));
  for (int k = 0; k < n; ++k) {
    e.segment<6>(6 * k) = PoseTangentError(r.cameras[k], t.cameras[k]);
  }
  e.tail<6>() = PoseTangentError(r.shared, t.shared);
  return e;
}

// The Cramer-Rao bound of the stacked parameters at the truth: the Fisher
// information of every corner, through central differences of its
// projection along each tangent direction.
Eigen::MatrixXd CramerRao(const Dataset& d, const Truth& t, double sigma) {
  const int n = static_cast<int>(t.cameras.size());
  const int p = 6 * (n + 1);
  const std::vector<Eigen::Vector3d> corners = CornersInTarget(*d.target);
  Eigen::MatrixXd fisher = Eigen::MatrixXd::Zero(p, p);
  const bool eih = d.setup == Setup::kEyeInHand;
  for (const Sample& s : d.samples) {
    for (const CameraView& v : s.views) {
      const int k = RigCameraIndex(d, v.camera);
      const CameraModel& model = d.cameras[k].model;
      auto project = [&](const Eigen::VectorXd& delta, int corner) {
        const Rigid3d own =
            RightPerturbed(t.cameras[k], delta.segment<6>(6 * k));
        const Rigid3d shared = RightPerturbed(t.shared, delta.tail<6>());
        const Rigid3d& bf = *s.base_from_flange;
        const Rigid3d camera_from_target =
            eih ? own.Inverse() * bf.Inverse() * shared
                : own.Inverse() * bf * shared;
        Eigen::Vector2d uv;
        Project(model, camera_from_target * corners[corner], &uv);
        return uv;
      };
      for (const CornerObservation& c : v.corners) {
        Eigen::MatrixXd j(2, p);
        const double h = 1e-6;
        for (int q = 0; q < p; ++q) {
          Eigen::VectorXd plus = Eigen::VectorXd::Zero(p), minus = plus;
          plus[q] = h;
          minus[q] = -h;
          j.col(q) = (project(plus, c.id) - project(minus, c.id)) / (2 * h);
        }
        fisher += j.transpose() * j / (sigma * sigma);
      }
    }
  }
  return fisher.inverse();
}

RigRefineInput PerturbedStart(const Truth& t) {
  RigRefineInput start;
  for (const Rigid3d& c : t.cameras) {
    start.cameras.push_back(testing::Perturb(c, 0.02, 0.01));
  }
  start.shared = testing::Perturb(t.shared, 0.02, 0.01);
  return start;
}

struct MonteCarlo {
  double mean_nees = 0.0;          // against the reported covariance
  double crb_ratio = 0.0;          // sqrt(mean e^T CRB^-1 e / p)
  double worst_coordinate = 0.0;   // max_j RMSE_j / sqrt(CRB_jj)
  int trials = 0;
  int dof = 0;
};

MonteCarlo RunMonteCarlo(Setup setup, uint64_t geometry_seed) {
  RigSceneOptions o;
  o.setup = setup;
  o.num_views = 15;
  o.pixel_noise = kPixelSigma;
  o.geometry_seed = geometry_seed;
  o.noise_seed = geometry_seed + 1000;
  const Dataset first = MakeRigScene(o);
  EXPECT_EQ(first.samples.size(), 15u);
  const Truth truth = TruthOf(first);
  const Eigen::MatrixXd crb = CramerRao(first, truth, kPixelSigma);
  const Eigen::MatrixXd crb_info = crb.inverse();
  const int p = static_cast<int>(crb.rows());
  MonteCarlo mc;
  mc.trials = Trials();
  mc.dof = p;
  Eigen::VectorXd squared = Eigen::VectorXd::Zero(p);
  double crb_sum = 0.0;
  for (int trial = 0; trial < mc.trials; ++trial) {
    o.noise_seed = testing::Rng()();
    const Dataset d = MakeRigScene(o);
    RigRefineResult result;
    RigRefineSummary summary;
    RefineOptions options;
    options.robot_noise = RobotNoise::kNone;
    EXPECT_TRUE(RefineRig(d, PerturbedStart(truth), options, &result, &summary))
        << summary.message;
    EXPECT_TRUE(result.covariance.ok());
    const Eigen::VectorXd e = Error(result, truth);
    const Eigen::MatrixXd cov =
        result.covariance.covariance.topLeftCorner(p, p);
    mc.mean_nees += e.dot(cov.ldlt().solve(e)) / mc.trials;
    crb_sum += e.dot(crb_info * e);
    squared += e.cwiseAbs2();
  }
  mc.crb_ratio = std::sqrt(crb_sum / mc.trials / p);
  for (int j = 0; j < p; ++j) {
    mc.worst_coordinate = std::max(
        mc.worst_coordinate, std::sqrt(squared[j] / mc.trials / crb(j, j)));
  }
  return mc;
}

void ExpectEfficientAndConsistent(const MonteCarlo& mc) {
  ::testing::Test::RecordProperty("trials", mc.trials);
  ::testing::Test::RecordProperty("mean_nees", std::to_string(mc.mean_nees));
  ::testing::Test::RecordProperty("rmse_over_crb",
                                  std::to_string(mc.crb_ratio));
  ::testing::Test::RecordProperty("worst_coordinate_rmse_over_crb",
                                  std::to_string(mc.worst_coordinate));
  const testing::Window nees = MeanChiSquareWindow(mc.dof, mc.trials);
  EXPECT_TRUE(nees.Contains(mc.mean_nees))
      << "mean NEES " << mc.mean_nees << " outside " << nees;
  const testing::Window chi = MeanChiSquareWindow(mc.dof, mc.trials);
  const double hi = std::sqrt(chi.hi / mc.dof);
  EXPECT_LE(mc.crb_ratio, hi) << "RMSE / CRB";
  EXPECT_GE(mc.crb_ratio, std::sqrt(chi.lo / mc.dof)) << "RMSE / CRB";
  // Each coordinate (Bonferroni over the dof windows).
  const testing::Window one =
      testing::RmseRatioWindow(mc.trials, testing::kFalseAlarmRate / mc.dof);
  EXPECT_LE(mc.worst_coordinate, one.hi);
  if (mc.trials >= 50) {
    EXPECT_LE(mc.crb_ratio, 1.1);
    EXPECT_GE(mc.mean_nees, 0.8 * mc.dof);
    EXPECT_LE(mc.mean_nees, 1.2 * mc.dof);
  }
}

TEST(RigRefinementTest, WristStereoPairReachesTheJointBound) {
  ExpectEfficientAndConsistent(RunMonteCarlo(handeye::Setup::kEyeInHand, 11));
}

TEST(RigRefinementTest, TwoStaticCamerasReachTheJointBound) {
  ExpectEfficientAndConsistent(RunMonteCarlo(handeye::Setup::kEyeToHand, 23));
}

TEST(RigRefinementTest, NoiseFreeDataGiveTheTruthAndDerivedNames) {
  for (handeye::Setup setup :
       {handeye::Setup::kEyeInHand, handeye::Setup::kEyeToHand}) {
    RigSceneOptions o;
    o.setup = setup;
    o.num_cameras = 3;
    o.pixel_noise = 0.0;
    const Dataset d = MakeRigScene(o);
    const Truth truth = TruthOf(d);
    RigRefineResult result;
    RigRefineSummary summary;
    RefineOptions options;
    options.robot_noise = RobotNoise::kNone;
    ASSERT_TRUE(RefineRig(d, PerturbedStart(truth), options, &result,
                          &summary))
        << summary.message;
    EXPECT_LT(Error(result, truth).cwiseAbs().maxCoeff(), 1e-7);
    ASSERT_EQ(result.derived.size(), 3u);
    EXPECT_EQ(result.derived[2].name, "cam1_from_cam2");
    const Rigid3d expected = truth.cameras[1].Inverse() * truth.cameras[2];
    EXPECT_LT(PoseTangentError(result.derived[2].pose, expected).norm(), 1e-7);
    // Labels: 3 cameras + shared + 3 derived, 6 each.
    EXPECT_EQ(result.covariance.labels.size(), 42u);
    EXPECT_EQ(result.covariance.labels[0],
              RigCameraUnknownName(setup, "cam0") + ".rx");
    EXPECT_EQ(result.covariance.labels[18],
              std::string(RigSharedUnknownName(setup)) + ".rx");
    EXPECT_EQ(result.covariance.labels[24], "cam0_from_cam1.rx");
  }
}

TEST(RigRefinementTest, CameraFromCameraJacobianMatchesFiniteDifferences) {
  const Rigid3d a = testing::RandomRigid(0.3), b = testing::RandomRigid(0.3);
  const Eigen::Matrix<double, 6, 12> j = CameraFromCameraJacobian(a, b);
  const Rigid3d d0 = a.Inverse() * b;
  const double h = 1e-6;
  for (int q = 0; q < 12; ++q) {
    Eigen::Matrix<double, 6, 1> delta = Eigen::Matrix<double, 6, 1>::Zero();
    delta[q % 6] = h;
    const Rigid3d ap = q < 6 ? RightPerturbed(a, delta) : a;
    const Rigid3d bp = q < 6 ? b : RightPerturbed(b, delta);
    const Rigid3d am = q < 6 ? RightPerturbed(a, -delta) : a;
    const Rigid3d bm = q < 6 ? b : RightPerturbed(b, -delta);
    const Eigen::Matrix<double, 6, 1> numeric =
        (PoseTangentError(ap.Inverse() * bp, d0) -
         PoseTangentError(am.Inverse() * bm, d0)) / (2 * h);
    EXPECT_LT((numeric - j.col(q)).norm(), 1e-6) << "column " << q;
  }
}

// Both cameras see every view: the shared unknown's bound is about 1/sqrt(2)
// of what either camera alone gives (the bound, so no noise enters).
TEST(RigRefinementTest, SharedUnknownIsBetterDeterminedThanByOneCamera) {
  RigSceneOptions o;
  o.pixel_noise = kPixelSigma;
  const Dataset d = MakeRigScene(o);
  const Truth truth = TruthOf(d);
  RefineOptions options;
  options.robot_noise = RobotNoise::kNone;
  options.known_pixel_sigma = kPixelSigma;
  auto shared_sigma = [&](const Dataset& rig, const RigRefineInput& start) {
    RigRefineResult result;
    RigRefineSummary summary;
    EXPECT_TRUE(RefineRig(rig, start, options, &result, &summary))
        << summary.message;
    const int at = 6 * static_cast<int>(rig.cameras.size());
    const Eigen::MatrixXd& c = result.covariance.covariance;
    return Eigen::Vector2d(std::sqrt(c.block(at, at, 3, 3).trace()),
                           std::sqrt(c.block(at + 3, at + 3, 3, 3).trace()));
  };
  const Eigen::Vector2d joint = shared_sigma(d, PerturbedStart(truth));
  for (int k = 0; k < 2; ++k) {
    Dataset one = d;
    one.cameras = {d.cameras[k]};
    for (Sample& s : one.samples) s.views = {s.views[k]};
    RigRefineInput start;
    start.cameras = {truth.cameras[k]};
    start.shared = truth.shared;
    const Eigen::Vector2d alone = shared_sigma(one, start);
    for (int i = 0; i < 2; ++i) {
      RecordProperty("camera" + std::to_string(k) +
                         (i == 0 ? "_rotation" : "_translation") +
                         "_joint_over_alone",
                     std::to_string(joint[i] / alone[i]));
      EXPECT_LT(joint[i], alone[i]);
      EXPECT_NEAR(joint[i] / alone[i], 1.0 / std::sqrt(2.0), 0.1)
          << "camera " << k << (i == 0 ? " rotation" : " translation");
    }
  }
}

// The rig scene has no robot model or joints: the options that need them
// are refused by name, as for one camera.
TEST(RigRefinementTest, RefusesWhatTheDataCannotGive) {
  RigSceneOptions o;
  const Dataset d = MakeRigScene(o);
  const Truth truth = TruthOf(d);
  RigRefineResult result;
  RigRefineSummary summary;
  RefineOptions options;
  options.refine_robot = true;
  EXPECT_FALSE(RefineRig(d, PerturbedStart(truth), options, &result, &summary));
  EXPECT_EQ(summary.status, RefineStatus::kInvalidInput);
  EXPECT_THAT(summary.message, ::testing::HasSubstr("refine_robot"));
  options = RefineOptions();
  options.robot_noise = RobotNoise::kJoints;
  EXPECT_FALSE(RefineRig(d, PerturbedStart(truth), options, &result, &summary));
  EXPECT_EQ(summary.status, RefineStatus::kInvalidInput);
  EXPECT_THAT(summary.message, ::testing::HasSubstr("joint corrections"));
}

// One camera's view of one sample shifted by 8 px (a bad view) among 0.3 px
// noise: the robust sequence rejects that view, named by sample and camera
// with the single camera's outlier-view reason, keeps every other view,
// and the answer stays within 5 sigma of the truth.
TEST(RigRefinementTest, RejectsAnOutlierViewOfOneCamera) {
  RigSceneOptions o;
  o.pixel_noise = kPixelSigma;
  Dataset d = MakeRigScene(o);
  const Truth truth = TruthOf(d);
  Sample& bad = d.samples[5];
  ASSERT_EQ(bad.views.size(), 2u);
  for (CornerObservation& c : bad.views[1].corners) {
    c.uv += Eigen::Vector2d(8.0, -3.0);
  }
  RigRefineResult result;
  RigRefineSummary summary;
  RefineOptions options;
  options.robot_noise = RobotNoise::kNone;
  ASSERT_TRUE(RefineRig(d, PerturbedStart(truth), options, &result,
                        &summary))
      << summary.message;
  ASSERT_EQ(summary.rejected_views.size(), 1u);
  EXPECT_EQ(summary.rejected_views[0].sample_id,
            bad.id + "/" + bad.views[1].camera);
  EXPECT_THAT(summary.rejected_views[0].reason,
              ::testing::StartsWith("outlier view: median residual"));
  int unused = 0;
  for (const RigViewResidual& v : summary.views) {
    if (v.used) continue;
    ++unused;
    EXPECT_EQ(v.sample_id, bad.id);
    EXPECT_EQ(v.camera, bad.views[1].camera);
    EXPECT_GT(v.rms_px, 5.0);
  }
  EXPECT_EQ(unused, 1);
  const Eigen::VectorXd e = Error(result, truth);
  const Eigen::MatrixXd& c = result.covariance.covariance;
  for (int i = 0; i < e.size(); ++i) {
    EXPECT_LT(std::abs(e[i]), 5.0 * std::sqrt(c(i, i))) << "row " << i;
  }
}

// refine_intrinsics on a rig: camera 'right' given with fx 1% and cx 4 px
// off, camera 'left' with its true model. Each camera's intrinsics block is
// refined and labelled by its id; the truth is within 5 sigma of every
// refined intrinsic and every transform, and the wrong start is not.
TEST(RigRefinementTest, RefinesEachCamerasIntrinsics) {
  RigSceneOptions o;
  o.pixel_noise = kPixelSigma;
  o.num_views = 20;
  Dataset d = MakeRigScene(o);
  const Truth truth = TruthOf(d);
  const CameraModel true_right = d.cameras[1].model;
  d.cameras[1].model.fx *= 1.01;
  d.cameras[1].model.cx += 4.0;
  RigRefineResult result;
  RigRefineSummary summary;
  RefineOptions options;
  options.robot_noise = RobotNoise::kNone;
  options.refine_intrinsics = true;
  ASSERT_TRUE(RefineRig(d, PerturbedStart(truth), options, &result,
                        &summary))
      << summary.message;
  ASSERT_EQ(result.camera_models.size(), 2u);
  const CovarianceReport& cov = result.covariance;
  auto std_of = [&](const std::string& label) {
    for (size_t i = 0; i < cov.labels.size(); ++i) {
      if (cov.labels[i] == label) return std::sqrt(cov.covariance(i, i));
    }
    ADD_FAILURE() << "no row " << label;
    return 0.0;
  };
  const CameraModel& right = result.camera_models[1];
  const double fx_std = std_of("right.fx"), cx_std = std_of("right.cx");
  EXPECT_LT(std::abs(right.fx - true_right.fx), 5.0 * fx_std);
  EXPECT_LT(std::abs(right.cx - true_right.cx), 5.0 * cx_std);
  EXPECT_GT(0.01 * true_right.fx, 5.0 * fx_std);  // the start was wrong
  EXPECT_GT(4.0, 5.0 * cx_std);
  EXPECT_GT(std_of("left.fy"), 0.0);
  const Eigen::VectorXd e = Error(result, truth);
  for (int i = 0; i < e.size(); ++i) {
    EXPECT_LT(std::abs(e[i]), 5.0 * std::sqrt(cov.covariance(i, i)))
        << "row " << i;
  }
  // 3 transforms + 2 x 4 intrinsics (pinhole: no distortion) + 1 derived.
  EXPECT_EQ(cov.labels.size(), 18u + 8u + 6u);
  EXPECT_EQ(summary.num_parameters, 18 + 8);
}

}  // namespace
}  // namespace handeye
