#include "core/target_symmetry.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace handeye
