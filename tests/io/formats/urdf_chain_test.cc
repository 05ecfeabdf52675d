// URDF robot models: the chain read with urdfdom against the same chain as
// modified DH (fixed joints folded), its limits, the refusals naming the
// link or joint, the export of a refined chain, and `robot: {urdf: ...}` in
// dataset.yaml with joint readings as a list or a mapping by name.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/kinematics.h"
#include "io/formats/dataset_io.h"
#include "io/formats/urdf_chain.h"
#include "tests/core/urdf_test_util.h"
#include "tests/io/io_test_util.h"

namespace handeye {
namespace {

// The gantry with limits on its three axes and its base 0.6 m up.
RobotModel Gantry() {
  RobotModel robot = testing::DhGantry();
  for (int i = 0; i < 3; ++i) {
    robot.joints[i].has_limits = true;
    robot.joints[i].lower = -0.1;
    robot.joints[i].upper = 0.9;
  }
  robot.base_from_link0 =
      Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 0.6));
  return robot;
}

double MaxFkDifference(const RobotModel& a, const RobotModel& b,
                       uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> q(a.NumJoints());
    for (double& v : q) v = u(rng);
    worst = std::max(worst, (ForwardKinematicsMatrix<double>(a, q.data()) -
                             ForwardKinematicsMatrix<double>(b, q.data()))
                                .cwiseAbs()
                                .maxCoeff());
  }
  return worst;
}

TEST(UrdfChain, MatchesTheDhTableWithFixedJointsFolded) {
  const testing::TempDir dir;
  for (const RobotModel& dh : {PandaRobot(), Gantry()}) {
    const std::string file =
        dir.Write(dh.name + ".urdf", testing::UrdfTextFromDh(dh, true));
    RobotModel urdf;
    std::string error;
    ASSERT_TRUE(LoadUrdfChain(file, "world", "flange", &urdf, &error))
        << error;
    ASSERT_EQ(urdf.NumJoints(), dh.NumJoints());
    EXPECT_EQ(urdf.urdf[0].name, "j1");
    EXPECT_EQ(urdf.urdf_source.file, file);
    EXPECT_LT(MaxFkDifference(dh, urdf, 3), 1e-12) << dh.name;
    for (int i = 0; i < dh.NumJoints(); ++i) {
      EXPECT_EQ(urdf.joints[i].type, dh.joints[i].type);
      // A revolute joint without limits is written as continuous.
      ASSERT_EQ(urdf.joints[i].has_limits, dh.joints[i].has_limits);
      EXPECT_EQ(urdf.joints[i].lower, dh.joints[i].lower);
      EXPECT_EQ(urdf.joints[i].upper, dh.joints[i].upper);
    }
  }
}

TEST(UrdfChain, RefusalsNameTheLinkOrJoint) {
  const testing::TempDir dir;
  const std::string good =
      dir.Write("panda.urdf", testing::UrdfTextFromDh(PandaRobot(), false));
  RobotModel model;
  std::string error;
  EXPECT_FALSE(LoadUrdfChain(good, "world", "hand", &model, &error));
  EXPECT_NE(error.find("unknown link 'hand'"), std::string::npos) << error;
  EXPECT_FALSE(LoadUrdfChain(good, "flange", "world", &model, &error));
  EXPECT_NE(error.find("does not connect"), std::string::npos) << error;
  EXPECT_NE(error.find("'world'"), std::string::npos) << error;
  const std::string broken = dir.Write("broken.urdf", "<robot name=\"x\">");
  EXPECT_FALSE(LoadUrdfChain(broken, "world", "flange", &model, &error));
  EXPECT_NE(error.find(broken), std::string::npos) << error;
  EXPECT_FALSE(LoadUrdfChain(dir.File("absent.urdf"), "world", "flange",
                             &model, &error));
  EXPECT_NE(error.find("no such file"), std::string::npos) << error;
  EXPECT_FALSE(LoadUrdfChain(dir.path(), "world", "flange", &model, &error));
}

// The refined chain exported and read back has the refined kinematics: the
// zero offsets folded into the joint origins.
TEST(UrdfChain, ExportCarriesTheCalibration) {
  const testing::TempDir dir;
  const std::string file =
      dir.Write("gantry.urdf", testing::UrdfTextFromDh(Gantry(), true));
  RobotModel urdf;
  std::string error;
  ASSERT_TRUE(LoadUrdfChain(file, "world", "flange", &urdf, &error)) << error;
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0.0, 0.01);
  std::vector<double> offsets(kUrdfParametersPerJoint * urdf.NumJoints());
  for (double& o : offsets) o = g(rng);
  const RobotModel refined = ApplyKinematicOffsets(urdf, offsets);
  const std::string out = dir.File("refined.urdf");
  ASSERT_TRUE(ExportUrdf(refined, out, &error)) << error;
  RobotModel back;
  ASSERT_TRUE(LoadUrdfChain(out, "world", "flange", &back, &error)) << error;
  EXPECT_LT(MaxFkDifference(refined, back, 4), 1e-9);
  EXPECT_GT(MaxFkDifference(urdf, back, 4), 1e-3);
}

std::string DatasetText(const std::string& joints) {
  return "format: handeye-dataset/1\nsetup: eye_to_hand\n"
         "units: {length: m, angle: rad}\n"
         "robot: {urdf: robots/gantry.urdf, base_link: world, tip_link: "
         "flange}\n"
         "samples:\n  - id: \"01\"\n    joints: " + joints +
         "\n    camera_from_target: {t: [0, 0, 0.5], rotvec: [0, 0, 0]}\n";
}

TEST(UrdfChain, DatasetRobotAndJointsByListOrName) {
  const testing::TempDir dir;
  dir.Write("robots/gantry.urdf", testing::UrdfTextFromDh(Gantry(), false));
  const std::string path = dir.File("dataset.yaml");
  Dataset list, named;
  std::string error;
  ASSERT_TRUE(ParseDataset(DatasetText("[0.1, 0.2, 0.3, 0.4]"), path, &list,
                           nullptr, &error))
      << error;
  ASSERT_TRUE(ParseDataset(
      DatasetText("{j4: 0.4, j2: 0.2, j1: 0.1, j3: 0.3}"), path, &named,
      nullptr, &error))
      << error;
  ASSERT_TRUE(list.robot.has_value() && list.robot->IsUrdf());
  EXPECT_EQ(*list.samples[0].joints, *named.samples[0].joints);
  EXPECT_EQ(*named.samples[0].joints,
            (std::vector<double>{0.1, 0.2, 0.3, 0.4}));
  EXPECT_LT(MaxFkDifference(Gantry(), *list.robot, 5), 1e-12);

  // Refusals: an unknown joint name, a missing one, a reading past the
  // URDF's limits, an unknown link.
  Dataset bad;
  EXPECT_FALSE(ParseDataset(DatasetText("{j1: 0, j2: 0, j3: 0, elbow: 0}"),
                            path, &bad, nullptr, &error));
  EXPECT_NE(error.find("unknown joint 'elbow'"), std::string::npos) << error;
  EXPECT_FALSE(ParseDataset(DatasetText("{j1: 0, j2: 0, j3: 0}"), path, &bad,
                            nullptr, &error));
  EXPECT_NE(error.find("missing joint 'j4'"), std::string::npos) << error;
  EXPECT_FALSE(ParseDataset(DatasetText("[1.5, 0, 0, 0]"), path, &bad,
                            nullptr, &error));
  EXPECT_NE(error.find("joint 'j1'"), std::string::npos) << error;
  std::string text = DatasetText("[0, 0, 0, 0]");
  text.replace(text.find("tip_link: flange"), 16, "tip_link: gripper");
  EXPECT_FALSE(ParseDataset(text, path, &bad, nullptr, &error));
  EXPECT_NE(error.find("unknown link 'gripper'"), std::string::npos) << error;
}

// A refined URDF chain written to a dataset or result (refined.robot: per
// joint {name, offset, origin}) reads back as the same chain.
TEST(UrdfChain, RefinedChainRoundTripsThroughTheDatasetFile) {
  const testing::TempDir dir;
  dir.Write("robots/gantry.urdf", testing::UrdfTextFromDh(Gantry(), false));
  const std::string path = dir.File("dataset.yaml");
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(ParseDataset(DatasetText("[0.1, 0.2, 0.3, 0.4]"), path,
                           &dataset, nullptr, &error))
      << error;
  std::vector<double> offsets(kUrdfParametersPerJoint * 4);
  for (size_t i = 0; i < offsets.size(); ++i) offsets[i] = 1e-3 * (i % 5);
  dataset.robot = ApplyKinematicOffsets(*dataset.robot, offsets);
  const std::string out = dir.File("copy.yaml");
  ASSERT_TRUE(WriteDataset(dataset, out, &error)) << error;
  Dataset back;
  ASSERT_TRUE(ReadDataset(out, &back, nullptr, &error)) << error;
  ASSERT_TRUE(back.robot.has_value() && back.robot->IsUrdf());
  EXPECT_LT(MaxFkDifference(*dataset.robot, *back.robot, 6), 1e-9);
}

}  // namespace
}  // namespace handeye
