#include "core/target_symmetry.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/kinematics.h"
#include "core/sim/synthetic_scene.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

TEST(TargetSymmetries, MapCornersOntoTheLayout) {
  for (int cols : {9, 7}) {
    TargetSpec target;
    target.type = TargetType::kChessboard;
    target.cols = cols;
    target.rows = 7;
    target.square = 0.02;
    const std::vector<TargetSymmetry> syms = TargetSymmetries(target);
    ASSERT_EQ(syms.size(), cols == 7 ? 4u : 2u);
    const std::vector<Eigen::Vector3d> points = CornersInTarget(target);
    for (const TargetSymmetry& sym : syms) {
      for (size_t k = 0; k < points.size(); ++k) {
        EXPECT_LT((sym.new_from_old * points[k] - points[sym.id_map[k]]).norm(),
                  1e-12);
      }
    }
  }
  TargetSpec asymmetric;
  asymmetric.type = TargetType::kAsymmetricCircles;
  asymmetric.cols = 4;
  asymmetric.rows = 11;
  asymmetric.square = 0.02;
  EXPECT_EQ(TargetSymmetries(asymmetric).size(), 1u);
}

TEST(ChooseTargetSymmetries, UndoesHalfTurnsFromTheRobotMotion) {
  for (const handeye::Setup setup :
       {handeye::Setup::kEyeInHand, handeye::Setup::kEyeToHand}) {
    SceneOptions options;
    options.setup = setup;
    options.views = 12;
    Dataset dataset;
    SceneTruth truth;
    std::string error;
    ASSERT_TRUE(SynthesizeScene(options, &dataset, &truth, &error)) << error;
    const std::vector<TargetSymmetry> syms = TargetSymmetries(*dataset.target);
    std::vector<Rigid3d> a, b;
    std::vector<int> turned;
    for (size_t i = 0; i < truth.views.size(); ++i) {
      const Rigid3d base_from_flange = truth.views[i].base_from_flange;
      a.push_back(setup == handeye::Setup::kEyeInHand ? base_from_flange
                                             : base_from_flange.Inverse());
      // Views 2, 5, 9 come back labelled half-turned: B in the turned frame.
      const bool flip = i == 2 || i == 5 || i == 9;
      turned.push_back(flip ? 1 : 0);
      const Rigid3d target_from_camera =
          truth.views[i].camera_from_target.Inverse();
      b.push_back(flip ? syms[1].new_from_old * target_from_camera
                       : target_from_camera);
    }
    // The symmetry that undoes a half turn is the half turn itself.
    EXPECT_EQ(ChooseTargetSymmetries(a, b, syms), turned);
  }
}

// A and B of a simulated 20-view eye-in-hand chessboard scene: A from the
// given robot model on the reported joints, B as the detector labels it
// (views in `turned` half-turned).
struct Motion {
  std::vector<Rigid3d> a, b;
};
Motion SceneMotion(const Dataset& dataset, const SceneTruth& truth,
                   const RobotModel& robot, const std::vector<int>& turned,
                   const TargetSymmetry& half_turn) {
  Motion m;
  for (size_t i = 0; i < truth.views.size(); ++i) {
    m.a.push_back(ForwardKinematics(robot, dataset.samples[i].joints.value()));
    const Rigid3d target_from_camera =
        truth.views[i].camera_from_target.Inverse();
    const bool flip = std::find(turned.begin(), turned.end(),
                                static_cast<int>(i)) != turned.end();
    m.b.push_back(flip ? half_turn.new_from_old * target_from_camera
                       : target_from_camera);
  }
  return m;
}

class DecideTargetLabelsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SceneOptions options;
    options.views = 20;
    std::string error;
    ASSERT_TRUE(SynthesizeScene(options, &dataset_, &truth_, &error)) << error;
    syms_ = TargetSymmetries(*dataset_.target);
    ASSERT_EQ(syms_.size(), 2u);  // the default board is not square
  }
  std::vector<int> Chosen(const TargetLabelDecision& d) const {
    std::vector<int> views;
    for (size_t i = 0; i < d.choice.size(); ++i) {
      if (d.choice[i] != 0) views.push_back(static_cast<int>(i));
    }
    return views;
  }
  Dataset dataset_;
  SceneTruth truth_;
  std::vector<TargetSymmetry> syms_;
};

TEST_F(DecideTargetLabelsTest, RelabelsTheTurnedViewsOfAConsistentScene) {
  // The truth's robot: the joints are noise-free, so A is exact.
  const std::vector<int> turned = {2, 5, 9, 14};
  const Motion m = SceneMotion(dataset_, truth_, truth_.robot, turned, syms_[1]);
  const TargetLabelDecision d = DecideTargetLabels(m.a, m.b, syms_);
  EXPECT_FALSE(d.implausible);
  EXPECT_EQ(d.proposed, 4);
  EXPECT_EQ(d.relabelled, 4);
  EXPECT_EQ(d.rejected, 0);
  EXPECT_EQ(Chosen(d), turned);
  for (size_t i = 0; i < d.choice.size(); ++i) {
    EXPECT_LT(d.residual_after[i], 1e-6) << i;
  }
  for (int i : turned) EXPECT_GT(d.residual_before[i], 5 * M_PI / 180) << i;
}

TEST_F(DecideTargetLabelsTest, ATurnedFirstViewIsTheOneRelabelled) {
  const std::vector<int> turned = {0, 7};
  const Motion m = SceneMotion(dataset_, truth_, truth_.robot, turned, syms_[1]);
  // The first-view reference would turn the 18 others.
  const std::vector<int> raw = ChooseTargetSymmetries(m.a, m.b, syms_);
  EXPECT_EQ(std::count(raw.begin(), raw.end(), 1), 18);
  const TargetLabelDecision d = DecideTargetLabels(m.a, m.b, syms_);
  EXPECT_FALSE(d.implausible);
  EXPECT_EQ(Chosen(d), turned);
}

TEST_F(DecideTargetLabelsTest, MoreThanAThirdTurnedIsImplausible) {
  // 7 of 20 views: over a third, whatever the cause.
  const std::vector<int> turned = {1, 3, 5, 7, 9, 11, 13};
  const Motion m = SceneMotion(dataset_, truth_, truth_.robot, turned, syms_[1]);
  const TargetLabelDecision d = DecideTargetLabels(m.a, m.b, syms_);
  EXPECT_TRUE(d.implausible);
  EXPECT_EQ(d.proposed, 7);
  EXPECT_TRUE(Chosen(d).empty());
  // 6 of 20 is not.
  const Motion six = SceneMotion(dataset_, truth_, truth_.robot,
                                 {1, 3, 5, 7, 9, 11}, syms_[1]);
  const TargetLabelDecision d6 = DecideTargetLabels(six.a, six.b, syms_);
  EXPECT_FALSE(d6.implausible);
  EXPECT_EQ(d6.relabelled, 6);
}

TEST_F(DecideTargetLabelsTest, AWrongDhKeyIsNotExplainedByTurningViews) {
  // Each nonzero DH length or twist of the nominal arm taken as 0 (a key
  // left out of the file): no view of this untouched scene may be relabelled.
  const RobotModel nominal = dataset_.robot.value();
  int wrong_models = 0, refused = 0, raw_flips = 0;
  for (size_t j = 0; j < nominal.joints.size(); ++j) {
    for (int key = 0; key < 3; ++key) {
      RobotModel wrong = nominal;
      double* value = key == 0   ? &wrong.joints[j].a
                      : key == 1 ? &wrong.joints[j].alpha
                                 : &wrong.joints[j].d;
      if (std::abs(*value) < 1e-9) continue;
      *value = 0.0;
      ++wrong_models;
      const Motion m = SceneMotion(dataset_, truth_, wrong, {}, syms_[1]);
      const std::vector<int> raw = ChooseTargetSymmetries(m.a, m.b, syms_);
      raw_flips += static_cast<int>(std::count(raw.begin(), raw.end(), 1));
      const TargetLabelDecision d = DecideTargetLabels(m.a, m.b, syms_);
      EXPECT_TRUE(Chosen(d).empty()) << "joint " << j << " key " << key;
      EXPECT_EQ(d.relabelled, 0);
      if (d.implausible) ++refused;
    }
  }
  EXPECT_GE(wrong_models, 4);
  // Unguarded, the motion test turns views of these scenes: the guard is
  // what keeps them.
  EXPECT_GT(raw_flips, wrong_models);
  EXPECT_GT(refused, 0);
}

}  // namespace
}  // namespace handeye
