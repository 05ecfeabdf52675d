// core/diagnosis.h: every spoiling of a simulated scene's poses, in both
// setups, is undone by the best interpretation (or one the data cannot
// tell apart from it), and the clean poses rank as given first. The
// expected interpretation is derived from the spoiling applied here, never
// from the code's output.
#include "core/diagnosis.h"

#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/rotation.h"
#include "core/sim/synthetic_scene.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using testing::GaussianVector;

Setup Other(Setup s) {
  return s == Setup::kEyeInHand ? Setup::kEyeToHand : Setup::kEyeInHand;
}

// The true poses of a simulated scene: base_from_flange exact,
// camera_from_target with 0.05 deg / 0.3 mm of noise per axis.
PoseReading TruePoses(Setup setup, uint64_t seed) {
  SceneOptions options;
  options.setup = setup;
  options.views = 20;
  options.use_joints = false;
  options.seed = seed;
  Dataset dataset;
  SceneTruth truth;
  std::string error;
  EXPECT_TRUE(SynthesizeScene(options, &dataset, &truth, &error)) << error;
  PoseReading r;
  for (size_t i = 0; i < dataset.samples.size(); ++i) {
    r.base_from_flange.push_back(*dataset.samples[i].base_from_flange);
    Rigid3d c = truth.views[i].camera_from_target;
    c.rotation = Eigen::Quaterniond(
        ExpSO3(GaussianVector(0.05 * kDegToRad)) * c.RotationMatrix());
    c.translation += GaussianVector(0.3e-3);
    r.camera_from_target.push_back(c);
  }
  return r;
}

// A rotation whose rotation vector (radians) was written in degrees and
// read as radians.
Rigid3d DegreesReadAsRadians(const Rigid3d& p) {
  Rigid3d out = p;
  out.rotation = Eigen::Quaterniond(ExpSO3(LogSO3(p.RotationMatrix()) *
                                           kRadToDeg));
  return out;
}

struct Spoiling {
  std::string name;
  // Makes the file's reading from the truth; may change the declared setup.
  std::function<void(PoseReading*, Setup*)> spoil;
  // The interpretation that undoes it (for a declared setup `declared`).
  std::function<Interpretation(Setup truth)> fix;
};

std::vector<Spoiling> Spoilings() {
  auto base = [](Setup s) {
    Interpretation in;
    in.setup = s;
    return in;
  };
  auto scale = [](std::vector<Rigid3d>* poses, double s) {
    for (Rigid3d& p : *poses) p.translation *= s;
  };
  std::vector<Spoiling> all;
  all.push_back({"clean", [](PoseReading*, Setup*) {}, base});
  all.push_back({"robot inverted",
                 [](PoseReading* r, Setup*) {
                   for (Rigid3d& p : r->base_from_flange) p = p.Inverse();
                 },
                 [base](Setup s) {
                   Interpretation in = base(s);
                   in.robot_inverted = true;
                   return in;
                 }});
  all.push_back({"camera inverted",
                 [](PoseReading* r, Setup*) {
                   for (Rigid3d& p : r->camera_from_target) p = p.Inverse();
                 },
                 [base](Setup s) {
                   Interpretation in = base(s);
                   in.camera_inverted = true;
                   return in;
                 }});
  all.push_back({"other setup declared",
                 [](PoseReading*, Setup* declared) {
                   *declared = Other(*declared);
                 },
                 base});
  for (double s : {1000.0, 0.001}) {
    all.push_back({"robot lengths x" + std::to_string(s),
                   [=](PoseReading* r, Setup*) {
                     scale(&r->base_from_flange, s);
                   },
                   [=](Setup t) {
                     Interpretation in = base(t);
                     in.robot_length_scale = 1.0 / s;
                     return in;
                   }});
    all.push_back({"camera lengths x" + std::to_string(s),
                   [=](PoseReading* r, Setup*) {
                     scale(&r->camera_from_target, s);
                   },
                   [=](Setup t) {
                     Interpretation in = base(t);
                     in.camera_length_scale = 1.0 / s;
                     return in;
                   }});
  }
  return all;
}

void Dump(const Diagnosis& d) {
  for (size_t i = 0; i < d.ranked.size() && i < 8; ++i) {
    const InterpretationFit& f = d.ranked[i];
    std::printf("%zu r%d c%d %s rs%g cs%g a%d rot %.4f deg rel %.5f t %.3f mm zr %.2f zt %.2f s %.2f ok %d eq %zu %s\n", i,
                f.interpretation.robot_inverted, f.interpretation.camera_inverted,
                SetupName(f.interpretation.setup), f.interpretation.robot_length_scale,
                f.interpretation.camera_length_scale, f.interpretation.angles_other_unit,
                f.rotation_rms * kRadToDeg, f.relative_translation, f.translation_rms * 1e3,
                f.rotation_ratio, f.translation_ratio, f.score, f.consistent, f.equivalent.size(), f.implausible.c_str());
  }
  std::printf("as given %d\n", d.as_given_index);
}

bool Undoes(const Diagnosis& d, const Interpretation& expected) {
  if (getenv("DUMP")) Dump(d);
  if (d.ranked.empty()) return false;
  if (d.Best().interpretation == expected) return true;
  for (int k : d.Best().equivalent) {
    if (d.ranked[k].interpretation == expected) return true;
  }
  return false;
}

TEST(DiagnosisTest, EverySpoilingIsUndoneInBothSetups) {
  for (handeye::Setup setup : {Setup::kEyeInHand, Setup::kEyeToHand}) {
    const PoseReading truth = TruePoses(setup, 7);
    for (const Spoiling& s : Spoilings()) {
      SCOPED_TRACE(std::string(SetupName(setup)) + ", " + s.name);
      DiagnosisInput input;
      input.declared_setup = setup;
      input.as_read = truth;
      input.camera_poses_measured = true;
      s.spoil(&input.as_read, &input.declared_setup);
      const Diagnosis d = DiagnoseInterpretations(input, DiagnosisOptions());
      ASSERT_FALSE(d.ranked.empty());
      EXPECT_TRUE(Undoes(d, s.fix(setup)))
          << "best: robot " << d.Best().interpretation.robot_inverted
          << " camera " << d.Best().interpretation.camera_inverted
          << " setup " << SetupName(d.Best().interpretation.setup)
          << " x" << d.Best().interpretation.robot_length_scale << " x"
          << d.Best().interpretation.camera_length_scale;
      EXPECT_TRUE(d.Best().consistent);
      if (s.name == "clean") {
        EXPECT_EQ(d.as_given_index, 0);
      } else {
        EXPECT_GT(d.as_given_index, 0);
        EXPECT_FALSE(d.ranked[d.as_given_index].consistent &&
                     d.ranked[d.as_given_index].implausible.empty());
      }
    }
  }
}

// Inverting the robot poses and swapping the setup give the same A_i: the
// diagnosis lists each as the other's equivalent.
TEST(DiagnosisTest, RobotInversionAndSetupSwapAreEquivalent) {
  PoseReading r = TruePoses(Setup::kEyeInHand, 11);
  for (Rigid3d& p : r.base_from_flange) p = p.Inverse();
  DiagnosisInput input;
  input.as_read = r;
  input.camera_poses_measured = true;
  const Diagnosis d = DiagnoseInterpretations(input, DiagnosisOptions());
  Interpretation swapped;
  swapped.setup = Setup::kEyeToHand;
  Interpretation inverted;
  inverted.robot_inverted = true;
  EXPECT_TRUE(Undoes(d, swapped));
  EXPECT_TRUE(Undoes(d, inverted));
  // The shorter robot side (the camera on the flange) is listed first.
  EXPECT_TRUE(d.Best().interpretation == inverted);
}

// Rotation vectors written in degrees and read as radians: the reading
// with the other angle unit wins.
TEST(DiagnosisTest, DegreesReadAsRadians) {
  for (handeye::Setup setup : {Setup::kEyeInHand, Setup::kEyeToHand}) {
    const PoseReading truth = TruePoses(setup, 5);
    DiagnosisInput input;
    input.declared_setup = setup;
    input.camera_poses_measured = true;
    input.has_other_angle_reading = true;
    input.other_angle_reading = truth;
    for (size_t i = 0; i < truth.base_from_flange.size(); ++i) {
      input.as_read.base_from_flange.push_back(
          DegreesReadAsRadians(truth.base_from_flange[i]));
      input.as_read.camera_from_target.push_back(
          DegreesReadAsRadians(truth.camera_from_target[i]));
    }
    const Diagnosis d = DiagnoseInterpretations(input, DiagnosisOptions());
    Interpretation expected;
    expected.setup = setup;
    expected.angles_other_unit = true;
    EXPECT_TRUE(Undoes(d, expected)) << SetupName(setup);
    EXPECT_GT(d.as_given_index, 0);
  }
}

// Robot poses from the joints cannot be inverted; the camera's own PnP
// poses neither: those interpretations are not tried.
TEST(DiagnosisTest, OnlyApplicableInterpretations) {
  DiagnosisInput input;
  input.as_read = TruePoses(Setup::kEyeInHand, 3);
  input.robot_poses_given = false;
  input.camera_poses_measured = false;
  const Diagnosis d = DiagnoseInterpretations(input, DiagnosisOptions());
  ASSERT_EQ(d.ranked.size(), 2u * 3u * 3u);  // setup x robot x camera scale
  for (const InterpretationFit& f : d.ranked) {
    EXPECT_FALSE(f.interpretation.robot_inverted);
    EXPECT_FALSE(f.interpretation.camera_inverted);
  }
  EXPECT_EQ(d.as_given_index, 0);
}

TEST(DiagnosisTest, TooFewViews) {
  DiagnosisInput input;
  input.as_read = TruePoses(Setup::kEyeInHand, 3);
  input.as_read.base_from_flange.resize(2);
  input.as_read.camera_from_target.resize(2);
  EXPECT_TRUE(DiagnoseInterpretations(input, DiagnosisOptions()).ranked.empty());
}

}  // namespace
}  // namespace handeye
