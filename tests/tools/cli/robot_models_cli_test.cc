// The handeye command on robot models: a simulated two-axis positioner
// (eye_to_hand, the target on its table) through `simulate
// --robot=positioner` and `calibrate --refine_robot` from corners, the
// refined chain predicting held-out target poses, and from pose-only samples
// with the default noise model (the pose sigma estimated); a URDF robot
// refined and exported with --export_urdf; the refusals.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/axyb_mapping.h"
#include "core/kinematics.h"
#include "core/rotation.h"
#include "io/formats/dataset_io.h"
#include "io/formats/result_io.h"
#include "io/formats/urdf_chain.h"
#include "tests/core/urdf_test_util.h"
#include "tests/test_util.h"
#include "tests/tools/cli/cli_test_util.h"

namespace handeye {
namespace {

class RobotModelsCli : public testing::CliTest {
 protected:
  RobotModelsCli() : CliTest("robot_models_cli") {}

  // Simulates the positioner scene: `views` views, DH perturbed by
  // 0.5 mm / 0.1 deg, 0.3 px, into sim/dataset.yaml.
  void Simulate(int views) {
    const testing::RunResult r = Run(
        "simulate --robot=positioner --setup=eye_to_hand --views=" +
        std::to_string(views) +
        " --dh_noise=0.5,0.1 --pixel_noise=0.3 --seed=3 --out=" +
        Path("sim"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::string error;
    ASSERT_TRUE(ReadDataset(Path("sim/dataset.yaml"), &dataset_, nullptr,
                            &error))
        << error;
    ASSERT_TRUE(dataset_.ground_truth.has_value());
    ASSERT_TRUE(dataset_.ground_truth->robot.has_value());
  }

  // camera_from_target of sample `i` under the ground truth.
  Rigid3d TrueCameraFromTarget(size_t i) const {
    const GroundTruth& truth = *dataset_.ground_truth;
    return SceneCameraFromTarget(
        Setup::kEyeToHand, truth.robot_side, truth.world_side,
        ForwardKinematics(*truth.robot, *dataset_.samples[i].joints));
  }

  // RMS (per axis) of the held-out target positions predicted by the
  // refined result against `measured`, samples [first, end).
  double HeldOutRms(const CalibrationResult& result,
                    const std::vector<Rigid3d>& measured, size_t first) const {
    double sum2 = 0.0;
    int n = 0;
    for (size_t i = first; i < dataset_.samples.size(); ++i) {
      const Rigid3d predicted = SceneCameraFromTarget(
          Setup::kEyeToHand, result.refined->robot_side,
          result.refined->world_side,
          ForwardKinematics(*result.refined->robot,
                            *dataset_.samples[i].joints));
      sum2 += (predicted.translation - measured[i].translation).squaredNorm();
      n += 3;
    }
    return std::sqrt(sum2 / n);
  }

  Dataset dataset_;
};

constexpr size_t kTraining = 30;

TEST_F(RobotModelsCli, PositionerFromCorners) {
  ASSERT_NO_FATAL_FAILURE(Simulate(40));
  std::vector<Rigid3d> truth(dataset_.samples.size());
  for (size_t i = 0; i < truth.size(); ++i) truth[i] = TrueCameraFromTarget(i);
  // Corners: the first 30 views calibrate, the last 10 are held out.
  Dataset training = dataset_;
  training.samples.resize(kTraining);
  training.ground_truth.reset();
  std::string error;
  ASSERT_TRUE(WriteDataset(training, Path("sim/train.yaml"), &error)) << error;
  testing::RunResult r =
      Run("calibrate --dataset=" + Path("sim/train.yaml") +
          " --refine_robot --loo=false --out=" + Path("corners"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  CalibrationResult corners;
  ASSERT_TRUE(ReadResult(Path("corners/result.yaml"), &corners, nullptr,
                         &error))
      << error;
  ASSERT_TRUE(corners.refined.has_value() && corners.refined->robot);
  // 0.3 px at ~0.6 m with f = 1400 px: the held-out target positions are
  // predicted to a fraction of a millimetre.
  EXPECT_LT(HeldOutRms(corners, truth, kTraining), 0.3e-3);
}

// Pose-only samples (camera_from_target measured with 0.2 mrad / 0.2 mm,
// no corners) with the default noise model, which estimates the pose
// measurement's sigma: --refine_robot succeeds and every free positioner
// parameter lands within 4 sigma of the simulated truth.
TEST_F(RobotModelsCli, PositionerFromPoseOnlySamples) {
  ASSERT_NO_FATAL_FAILURE(Simulate(kTraining));
  constexpr double kRot = 2e-4, kTrans = 2e-4;
  Dataset poses = dataset_;
  for (size_t i = 0; i < poses.samples.size(); ++i) {
    Sample& s = poses.samples[i];
    const Rigid3d c = TrueCameraFromTarget(i);
    s.corners.clear();
    s.camera_from_target = Rigid3d::FromRotationTranslation(
        c.RotationMatrix() * ExpSO3(testing::GaussianVector(kRot)),
        c.translation + testing::GaussianVector(kTrans));
  }
  poses.target.reset();
  poses.camera.reset();
  const RobotModel true_robot = *poses.ground_truth->robot;
  poses.ground_truth.reset();
  std::string error;
  ASSERT_TRUE(WriteDataset(poses, Path("sim/poses.yaml"), &error)) << error;
  const testing::RunResult r =
      Run("calibrate --dataset=" + Path("sim/poses.yaml") +
          " --refine_robot --loo=false --out=" + Path("poses"));
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  CalibrationResult result;
  ASSERT_TRUE(ReadResult(Path("poses/result.yaml"), &result, nullptr, &error))
      << error;
  ASSERT_TRUE(result.refined.has_value() && result.refined->robot);
  ASSERT_TRUE(result.uncertainty.has_value());
  const RobotModel& nominal = *poses.robot;
  int checked = 0, nominal_off = 0;
  for (const ResultParameter& p : result.uncertainty->parameters) {
    int joint = 0;
    char field[16] = {0};
    if (std::sscanf(p.name.c_str(), "robot.joint%d.%15s", &joint, field) !=
        2) {
      continue;
    }
    ASSERT_GE(joint, 1);
    ASSERT_LE(joint, true_robot.NumJoints());
    // In the parameter's unit (mm, deg).
    auto value = [&](const DhJoint& j, const std::string& f) {
      if (f == "a") return j.a * 1e3;
      if (f == "d") return j.d * 1e3;
      if (f == "alpha") return j.alpha * kRadToDeg;
      return j.theta * kRadToDeg;
    };
    const std::string f = field;
    if (f != "a" && f != "d" && f != "alpha" && f != "theta") continue;
    const double truth = value(true_robot.joints[joint - 1], f);
    const double start = value(nominal.joints[joint - 1], f);
    nominal_off += std::abs(start - truth) > 4.0 * p.stddev;
    ASSERT_GT(p.stddev, 0.0) << p.name;
    EXPECT_LT(std::abs(p.value - truth), 4.0 * p.stddev)
        << p.name << " " << p.value << " vs " << truth << " " << p.unit;
    ++checked;
  }
  EXPECT_GE(checked, 2);
  // The nominal chain is measurably off: the test can tell.
  EXPECT_GE(nominal_off, 1);
}

TEST_F(RobotModelsCli, UrdfRobotRefinedAndExported) {
  ASSERT_NO_FATAL_FAILURE(Simulate(30));
  // The same positioner as a URDF file; the samples name their joints.
  const RobotModel nominal = PositionerRobot();
  {
    std::ofstream(Path("sim/positioner.urdf"))
        << testing::UrdfTextFromDh(nominal, false);
  }
  std::string text = DatasetToYaml(dataset_);
  const size_t robot = text.find("\nrobot:");
  ASSERT_NE(robot, std::string::npos);
  const size_t end = text.find("\n", text.find("last_from_flange", robot));
  text.replace(robot + 1, end - robot - 1,
               "robot: {urdf: positioner.urdf, base_link: world, tip_link: "
               "flange}");
  {
    std::ofstream(Path("sim/urdf.yaml")) << text;
  }
  testing::RunResult r =
      Run("calibrate --dataset=" + Path("sim/urdf.yaml") +
          " --refine_robot --loo=false --out=" + Path("cal") +
          " --export_urdf=" + Path("cal/refined.urdf"));
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(ReadResult(Path("cal/result.yaml"), &result, nullptr, &error))
      << error;
  ASSERT_TRUE(result.refined.has_value() && result.refined->robot);
  ASSERT_TRUE(result.refined->robot->IsUrdf());
  RobotModel exported;
  ASSERT_TRUE(LoadUrdfChain(Path("cal/refined.urdf"), "world", "flange",
                            &exported, &error))
      << error;
  // The exported file has the refined kinematics.
  for (const Sample& s : dataset_.samples) {
    const Rigid3d a = ForwardKinematics(*result.refined->robot, *s.joints);
    const Rigid3d b = ForwardKinematics(exported, *s.joints);
    EXPECT_LT((a.translation - b.translation).norm(), 1e-9);
  }
  // And the truth's: with the refined unknowns, the exported chain
  // predicts every view's true camera_from_target to 0.15 mm RMS per axis
  // (the 0.3 px noise), where the nominal chain (DH off by 0.5 mm / 0.1 deg)
  // is off by more than that: the comparison can tell the two apart.
  const auto rms_against_truth = [&](const RobotModel& robot) {
    double sum2 = 0.0;
    for (size_t i = 0; i < dataset_.samples.size(); ++i) {
      const Rigid3d predicted = SceneCameraFromTarget(
          Setup::kEyeToHand, result.refined->robot_side,
          result.refined->world_side,
          ForwardKinematics(robot, *dataset_.samples[i].joints));
      sum2 += (predicted.translation - TrueCameraFromTarget(i).translation)
                  .squaredNorm();
    }
    return 1e3 * std::sqrt(sum2 / (3.0 * dataset_.samples.size()));
  };
  const double exported_mm = rms_against_truth(exported);
  const double nominal_mm = rms_against_truth(nominal);
  EXPECT_LT(exported_mm, 0.15) << "nominal " << nominal_mm << " mm";
  EXPECT_GT(nominal_mm, 0.15) << "exported " << exported_mm << " mm";
  // The refusals: no --refine_robot; a DH robot; a bad link name.
  r = Run("calibrate --dataset=" + Path("sim/urdf.yaml") + " --out=" +
          Path("x") + " --export_urdf=" + Path("x.urdf"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--export_urdf needs --refine_robot"),
            std::string::npos)
      << r.err;
  r = Run("calibrate --dataset=" + Path("sim/dataset.yaml") +
          " --refine_robot --out=" + Path("x") + " --export_urdf=" +
          Path("x.urdf"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("needs a URDF robot"), std::string::npos) << r.err;
  std::string bad = text;
  bad.replace(bad.find("tip_link: flange"), 16, "tip_link: table");
  {
    std::ofstream(Path("sim/bad.yaml")) << bad;
  }
  r = Run("calibrate --dataset=" + Path("sim/bad.yaml") +
          " --refine_robot --out=" + Path("y"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown link 'table'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(Path("y/result.yaml")));
}

}  // namespace
}  // namespace handeye
