// Helpers of the simulator tests: a scene with its truth, the chain's
// camera_from_target, moments.
#ifndef HANDEYE_TESTS_CORE_SIM_SCENE_TEST_UTIL_H_
#define HANDEYE_TESTS_CORE_SIM_SCENE_TEST_UTIL_H_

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

namespace handeye {
namespace testing {

struct Scene {
  Dataset dataset;
  SceneTruth truth;
};

inline Scene MakeScene(const SceneOptions& options) {
  Scene scene;
  std::string error;
  EXPECT_TRUE(SynthesizeScene(options, &scene.dataset, &scene.truth, &error))
      << error;
  return scene;
}

// camera_from_target through the dataset's ground truth and the true joints:
// the chain a calibration would use.
inline Rigid3d ChainCameraFromTarget(const Scene& scene, int view) {
  const GroundTruth& gt = *scene.dataset.ground_truth;
  const Rigid3d base_from_flange =
      ForwardKinematics(scene.truth.robot, scene.truth.views[view].true_joints);
  return SceneCameraFromTarget(
      scene.dataset.setup, gt.robot_side, gt.world_side, base_from_flange);
}

// observed - projected(truth) for every corner of every view, both axes.
inline std::vector<double> ResidualCoordinates(const Scene& scene,
                                        bool skip_outliers) {
  const std::vector<Eigen::Vector3d> corners =
      CornersInTarget(*scene.dataset.target);
  std::vector<double> out;
  for (size_t v = 0; v < scene.dataset.samples.size(); ++v) {
    const Rigid3d camera_from_target =
        ChainCameraFromTarget(scene, static_cast<int>(v));
    const std::vector<int>& outliers = scene.truth.views[v].outlier_ids[0];
    for (const CornerObservation& c : scene.dataset.samples[v].corners) {
      if (skip_outliers &&
          std::binary_search(outliers.begin(), outliers.end(), c.id)) {
        continue;
      }
      Eigen::Vector2d uv;
      EXPECT_TRUE(Project(
          *scene.dataset.camera, camera_from_target * corners[c.id], &uv));
      out.push_back(c.uv.x() - uv.x());
      out.push_back(c.uv.y() - uv.y());
    }
  }
  return out;
}

inline double Mean(const std::vector<double>& x) {
  double sum = 0.0;
  for (double v : x) sum += v;
  return sum / x.size();
}
inline double StdDev(const std::vector<double>& x) {
  const double mean = Mean(x);
  double sum = 0.0;
  for (double v : x) sum += (v - mean) * (v - mean);
  return std::sqrt(sum / (x.size() - 1));
}

}  // namespace testing
}  // namespace handeye

#endif  // HANDEYE_TESTS_CORE_SIM_SCENE_TEST_UTIL_H_
