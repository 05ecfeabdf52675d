// Helpers of the tools/calib tests: a simulated eye-in-hand dataset and the
// reprojection of a view's corners written out by hand (independent of
// tools/calib's residual code).
#ifndef HANDEYE_TESTS_TOOLS_CALIB_CALIB_TEST_UTIL_H_
#define HANDEYE_TESTS_TOOLS_CALIB_CALIB_TEST_UTIL_H_

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/camera.h"
#include "core/dataset.h"
#include "core/sim/synthetic_scene.h"
#include "core/target.h"

namespace handeye {
namespace testing {

inline Dataset SimulatedDataset(int views, double pixel_noise, uint64_t seed) {
  SceneOptions options;
  options.setup = Setup::kEyeInHand;
  options.views = views;
  options.pixel_noise = pixel_noise;
  options.seed = seed;
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(SynthesizeScene(options, &dataset, nullptr, &error)) << error;
  return dataset;
}

// Sum of squared pixel residuals of `sample`'s corners through eye-in-hand
// flange_from_camera, base_from_target and the sample's measured robot
// pose: camera_from_target = (base_from_flange flange_from_camera)^-1
// base_from_target. *count gets the corners.
inline double HandSumSquares(const Dataset& dataset, const Sample& sample,
                             const Rigid3d& flange_from_camera,
                             const Rigid3d& base_from_target, int* count) {
  Rigid3d base_from_flange;
  EXPECT_TRUE(SampleBaseFromFlange(dataset, sample, &base_from_flange));
  const Rigid3d camera_from_target =
      (base_from_flange * flange_from_camera).Inverse() * base_from_target;
  const std::vector<Eigen::Vector3d> points = CornersInTarget(*dataset.target);
  double sum = 0.0;
  *count = 0;
  for (const CornerObservation& c : sample.corners) {
    const Eigen::Vector3d p = camera_from_target.rotation * points[c.id] +
                              camera_from_target.translation;
    Eigen::Vector2d uv;
    EXPECT_TRUE(Project(*dataset.camera, p, &uv));
    sum += (c.uv - uv).squaredNorm();
    ++*count;
  }
  return sum;
}

}  // namespace testing
}  // namespace handeye

#endif  // HANDEYE_TESTS_TOOLS_CALIB_CALIB_TEST_UTIL_H_
