// Pose-only outlier rejection reaches its fixed point
// (refine/internal/outlier_rejection.h): on 42 pose pairs with a few
// moderate outliers, one gross pair added must not change what else is
// rejected. The set rejected with the gross pair is the set rejected
// without it, plus it; and the kept set is self-consistent: refitting on
// the kept pairs alone rejects nothing more.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "core/rotation.h"
#include "core/sim/synthetic_scene.h"
#include "refine/refinement.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::set<std::string> Rejected(const RefineSummary& summary) {
  std::set<std::string> ids;
  for (const RejectedView& v : summary.rejected_views) ids.insert(v.sample_id);
  return ids;
}

std::string Names(const std::set<std::string>& ids) {
  std::string text;
  for (const std::string& id : ids) text += id + " ";
  return text;
}

// 42 eye-in-hand pose pairs (0.05 deg, 0.5 mm per axis), every seventh
// with an extra error of 3-6 sigma on its translation (the borderline
// cases whose fate a gross pair could change) and a 43rd pair 30 deg and
// 300 mm off.
Dataset PosePairs(uint64_t seed, SceneTruth* truth) {
  SceneOptions options;
  options.views = 43;
  options.use_joints = false;
  options.seed = seed;
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(SynthesizeScene(options, &dataset, truth, &error)) << error;
  dataset.target.reset();
  dataset.camera.reset();
  const double sigma_r = 0.05 * kDeg, sigma_t = 0.5e-3;
  for (size_t i = 0; i < dataset.samples.size(); ++i) {
    Sample& s = dataset.samples[i];
    s.corners.clear();
    const Rigid3d exact =
        (*s.base_from_flange * truth->robot_side).Inverse() *
        truth->world_side;
    Eigen::Vector3d dt = testing::GaussianVector(sigma_t);
    if (i % 7 == 3) {
      dt += testing::Uniform(3.0, 6.0) * sqrt(3.0) * sigma_t *
            testing::RandomRotation().col(0);
    }
    Eigen::Matrix3d r = exact.RotationMatrix() *
                        ExpSO3(testing::GaussianVector(sigma_r));
    if (i == 42) {
      r = r * ExpSO3(Eigen::Vector3d(30.0 * kDeg, 0.0, 0.0));
      dt += Eigen::Vector3d(0.3, 0.0, 0.0);
    }
    s.camera_from_target =
        Rigid3d::FromRotationTranslation(r, exact.translation + dt);
  }
  return dataset;
}

TEST(PoseOutlierFixedPointTest, GrossPairDoesNotShieldOthers) {
  int with_rejections = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    SceneTruth truth;
    const Dataset with = PosePairs(seed, &truth);
    Dataset without = with;
    without.samples.pop_back();
    const std::string gross_id = with.samples.back().id;
    const RefineInput start{truth.robot_side, truth.world_side};
    RefineOptions options;
    RefineResult result;
    RefineSummary with_summary, without_summary;
    ASSERT_TRUE(Refine(with, start, options, &result, &with_summary))
        << with_summary.message;
    ASSERT_TRUE(Refine(without, start, options, &result, &without_summary))
        << without_summary.message;
    std::set<std::string> expected = Rejected(without_summary);
    expected.insert(gross_id);
    EXPECT_EQ(Rejected(with_summary), expected)
        << "seed " << seed << ": with the gross pair "
        << Names(Rejected(with_summary)) << "; without "
        << Names(Rejected(without_summary));
    with_rejections += Rejected(without_summary).empty() ? 0 : 1;

    // The fixed point: the kept pairs alone reject nothing.
    Dataset kept = without;
    const std::set<std::string> out = Rejected(without_summary);
    kept.samples.erase(
        std::remove_if(kept.samples.begin(), kept.samples.end(),
                       [&](const Sample& s) { return out.count(s.id) > 0; }),
        kept.samples.end());
    RefineSummary kept_summary;
    ASSERT_TRUE(Refine(kept, start, options, &result, &kept_summary));
    EXPECT_TRUE(Rejected(kept_summary).empty())
        << "seed " << seed << ": the kept pairs reject "
        << Names(Rejected(kept_summary));
  }
  // The borderline pairs are rejected in most runs (else the test sees
  // nothing).
  EXPECT_GE(with_rejections, 8);
}

}  // namespace
}  // namespace handeye
