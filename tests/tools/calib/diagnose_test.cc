// tools/calib/diagnose.h on datasets: simulated corner datasets (robot
// poses and joints), pose-only sets and a file with rotation vectors in
// degrees, each spoiled here one way at a time; the best interpretation
// (or its equivalent) must be the one that undoes the spoiling, and
// applying it must give back the true poses.
#include "tools/calib/diagnose.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/axyb_mapping.h"
#include "core/rotation.h"
#include "core/sim/synthetic_rig.h"
#include "core/sim/synthetic_scene.h"
#include "io/formats/dataset_io.h"
#include "io/formats/diagnose_io.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;

Setup Other(Setup s) {
  return s == Setup::kEyeInHand ? Setup::kEyeToHand : Setup::kEyeInHand;
}

Dataset Scene(Setup setup, bool joints, uint64_t seed,
              SceneTruth* truth = nullptr) {
  SceneOptions options;
  options.setup = setup;
  options.views = 15;
  options.use_joints = joints;
  options.seed = seed;
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(SynthesizeScene(options, &dataset, truth, &error)) << error;
  return dataset;
}

DatasetDiagnosis Diagnose(const Dataset& dataset,
                          const std::string& path = "") {
  DiagnoseOptions options;
  options.dataset_path = path;
  DatasetDiagnosis out;
  std::string error;
  bool undetermined = false;
  EXPECT_TRUE(DiagnoseDataset(options, dataset, &out, &error, &undetermined))
      << error;
  return out;
}

bool Undoes(const Diagnosis& d, const Interpretation& expected) {
  if (d.ranked.empty()) return false;
  if (d.Best().interpretation == expected) return true;
  for (int k : d.Best().equivalent) {
    if (d.ranked[k].interpretation == expected) return true;
  }
  return false;
}

Interpretation Expected(Setup setup) {
  Interpretation in;
  in.setup = setup;
  return in;
}

// Corners and measured robot poses, in both setups.
TEST(DiagnoseTest, CornerDatasetsWithRobotPoses) {
  for (handeye::Setup setup : {Setup::kEyeInHand, Setup::kEyeToHand}) {
    SCOPED_TRACE(SetupName(setup));
    const Dataset clean = Scene(setup, false, 3);
    const DatasetDiagnosis c = Diagnose(clean);
    EXPECT_TRUE(c.images);
    EXPECT_EQ(c.file.diagnosis.as_given_index, 0);
    EXPECT_THAT(c.file.fix, ::testing::StartsWith("none:"));

    Dataset inverted = clean;
    for (Sample& s : inverted.samples) {
      s.base_from_flange = s.base_from_flange->Inverse();
    }
    const DatasetDiagnosis i = Diagnose(inverted);
    Interpretation want = Expected(setup);
    want.robot_inverted = true;
    EXPECT_TRUE(Undoes(i.file.diagnosis, want));
    EXPECT_TRUE(Undoes(i.file.diagnosis, Expected(Other(setup))));
    EXPECT_THAT(i.file.fix, HasSubstr("flange_from_base"));
    EXPECT_THAT(i.file.fix, HasSubstr("--robot_pose=flange_from_base"));
    EXPECT_THAT(i.file.fix, HasSubstr(std::string("setup: ") +
                                      SetupName(Other(setup))));
    // The fixed dataset's robot poses are the true ones.
    const Dataset fixed = ApplyInterpretationToDataset(
        inverted, i.file.diagnosis.Best().interpretation);
    for (size_t k = 0; k < fixed.samples.size(); ++k) {
      const Rigid3d a =
          AxybA(fixed.setup, *fixed.samples[k].base_from_flange);
      const Rigid3d b = AxybA(setup, *clean.samples[k].base_from_flange);
      EXPECT_LT((a.translation - b.translation).norm(), 1e-9);
    }

    for (double s : {1000.0, 0.001}) {
      Dataset scaled = clean;
      for (Sample& sample : scaled.samples) {
        sample.base_from_flange->translation *= s;
      }
      Interpretation robot = Expected(setup);
      robot.robot_length_scale = 1.0 / s;
      const DatasetDiagnosis r = Diagnose(scaled);
      EXPECT_TRUE(Undoes(r.file.diagnosis, robot)) << "robot x" << s;
      EXPECT_GT(r.file.diagnosis.as_given_index, 0);

      Dataset target = clean;
      target.target->square *= s;
      Interpretation camera = Expected(setup);
      camera.camera_length_scale = 1.0 / s;
      const DatasetDiagnosis t = Diagnose(target);
      EXPECT_TRUE(Undoes(t.file.diagnosis, camera)) << "target x" << s;
      EXPECT_THAT(t.file.fix, HasSubstr("target.square"));
      const Dataset fixed_target = ApplyInterpretationToDataset(
          target, t.file.diagnosis.Best().interpretation);
      EXPECT_NEAR(fixed_target.target->square, clean.target->square, 1e-12);
    }

    Dataset swapped = clean;
    swapped.setup = Other(setup);
    EXPECT_TRUE(Undoes(Diagnose(swapped).file.diagnosis, Expected(setup)));
  }
}

// Joints through the robot model: the setup and the model's length unit.
TEST(DiagnoseTest, JointDatasets) {
  for (handeye::Setup setup : {Setup::kEyeInHand, Setup::kEyeToHand}) {
    SCOPED_TRACE(SetupName(setup));
    const Dataset clean = Scene(setup, true, 4);
    const DatasetDiagnosis c = Diagnose(clean);
    EXPECT_TRUE(c.joints);
    EXPECT_EQ(c.file.diagnosis.as_given_index, 0);
    for (const InterpretationFit& f : c.file.diagnosis.ranked) {
      EXPECT_FALSE(f.interpretation.robot_inverted);
    }
    Dataset swapped = clean;
    swapped.setup = Other(setup);
    EXPECT_TRUE(Undoes(Diagnose(swapped).file.diagnosis, Expected(setup)));

    // The robot model written in mm and read as m: every length x1000.
    Dataset mm = clean;
    for (DhJoint& j : mm.robot->joints) {
      j.a *= 1000.0;
      j.d *= 1000.0;
    }
    mm.robot->base_from_link0.translation *= 1000.0;
    mm.robot->last_from_flange.translation *= 1000.0;
    Interpretation want = Expected(setup);
    want.robot_length_scale = 0.001;
    const DatasetDiagnosis d = Diagnose(mm);
    EXPECT_TRUE(Undoes(d.file.diagnosis, want));
    EXPECT_THAT(d.file.fix, HasSubstr("robot model's lengths"));
  }
}

// Pose-only samples: the camera poses' direction and lengths too.
TEST(DiagnoseTest, PoseOnlyDatasets) {
  for (handeye::Setup setup : {Setup::kEyeInHand, Setup::kEyeToHand}) {
    SCOPED_TRACE(SetupName(setup));
    SceneTruth truth;
    Dataset clean = Scene(setup, false, 6, &truth);
    for (size_t k = 0; k < clean.samples.size(); ++k) {
      clean.samples[k].corners.clear();
      clean.samples[k].camera_from_target = truth.views[k].camera_from_target;
    }
    EXPECT_EQ(Diagnose(clean).file.diagnosis.as_given_index, 0);
    Dataset inverted = clean;
    for (Sample& s : inverted.samples) {
      s.camera_from_target = s.camera_from_target->Inverse();
    }
    const DatasetDiagnosis d = Diagnose(inverted);
    Interpretation want = Expected(setup);
    want.camera_inverted = true;
    EXPECT_TRUE(Undoes(d.file.diagnosis, want));
    EXPECT_THAT(d.file.fix, HasSubstr("target_from_camera"));
    Dataset mm = clean;
    for (Sample& s : mm.samples) s.camera_from_target->translation *= 1000.0;
    Interpretation scale = Expected(setup);
    scale.camera_length_scale = 0.001;
    EXPECT_TRUE(Undoes(Diagnose(mm).file.diagnosis, scale));
  }
}

// A camera rig is diagnosed on its first camera: the robot poses inverted
// on a stereo pair in both setups.
TEST(DiagnoseTest, CameraRigOnItsFirstCamera) {
  for (handeye::Setup setup : {Setup::kEyeInHand, Setup::kEyeToHand}) {
    SCOPED_TRACE(SetupName(setup));
    RigSceneOptions options;
    options.setup = setup;
    const Dataset clean = MakeRigScene(options);
    ASSERT_FALSE(clean.samples.empty());
    const DatasetDiagnosis c = Diagnose(clean);
    EXPECT_EQ(c.file.camera, clean.cameras.front().id);
    EXPECT_EQ(c.file.diagnosis.as_given_index, 0);
    Dataset inverted = clean;
    for (Sample& s : inverted.samples) {
      s.base_from_flange = s.base_from_flange->Inverse();
    }
    Interpretation want = Expected(setup);
    want.robot_inverted = true;
    EXPECT_TRUE(Undoes(Diagnose(inverted).file.diagnosis, want));
  }
}

std::string Vector(const Eigen::Vector3d& v) {
  char buffer[128];
  std::snprintf(buffer, sizeof(buffer), "[%.12g, %.12g, %.12g]", v[0], v[1],
                v[2]);
  return buffer;
}

// A pose-only file whose rotation vectors are in degrees but which says
// nothing of units: read as radians. diagnose reads it again with
// units.angle swapped, and that reading wins.
TEST(DiagnoseTest, RotationVectorsInDegreesReadAsRadians) {
  SceneTruth truth;
  const Dataset clean = Scene(Setup::kEyeInHand, false, 8, &truth);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("handeye_diagnose_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "dataset.yaml").string();
  {
    std::ofstream out(path);
    out << "format: handeye-dataset/1\nsetup: eye_in_hand\nsamples:\n";
    for (size_t k = 0; k < clean.samples.size(); ++k) {
      const Rigid3d& a = *clean.samples[k].base_from_flange;
      const Rigid3d& c = truth.views[k].camera_from_target;
      out << "  - {id: \"" << k << "\", base_from_flange: {t: "
          << Vector(a.translation) << ", rotvec: "
          << Vector(LogSO3(a.RotationMatrix()) * kRadToDeg)
          << "}, camera_from_target: {t: " << Vector(c.translation)
          << ", rotvec: " << Vector(LogSO3(c.RotationMatrix()) * kRadToDeg)
          << "}}\n";
    }
  }
  Dataset read;
  std::string error;
  ASSERT_TRUE(ReadDataset(path, &read, nullptr, &error)) << error;
  const DatasetDiagnosis d = Diagnose(read, path);
  Interpretation want = Expected(Setup::kEyeInHand);
  want.angles_other_unit = true;
  EXPECT_TRUE(Undoes(d.file.diagnosis, want));
  EXPECT_THAT(d.file.fix, HasSubstr("units.angle"));
  // diagnose.yaml's fields.
  const std::string yaml = DiagnoseToYaml(d.file);
  EXPECT_THAT(yaml, HasSubstr("format: \"handeye-diagnose/1\""));
  EXPECT_THAT(yaml, HasSubstr("angle_unit: deg_as_rad"));
  EXPECT_THAT(yaml, HasSubstr("as_given_rank: " +
                              std::to_string(d.file.diagnosis.as_given_index +
                                             1)));
  EXPECT_THAT(yaml, HasSubstr("sha256: \""));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace handeye
