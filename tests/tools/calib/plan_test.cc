// Planning the next views (tools/calib/plan.h): the per-view information
// against the Cramer-Rao bound of refine/crlb.h, the planned views against
// random picks judged by that bound at the truth, the suggestions for the
// report, the predicted visibility and the refusals.
#include "tools/calib/plan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "core/rotation.h"
#include "core/sim/synthetic_scene.h"
#include "core/statistics.h"
#include "refine/crlb.h"
#include "refine/refinement.h"
#include "refine/view_information.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;

constexpr double kPixelNoise = 0.3;

struct Scene {
  Dataset dataset;
  SceneTruth truth;
};

Scene MakeScene(Setup setup, int views, uint64_t seed,
                const std::string& id_prefix = "") {
  SceneOptions options;
  options.setup = setup;
  options.views = views;
  options.pixel_noise = kPixelNoise;
  options.seed = seed;
  Scene scene;
  std::string error;
  EXPECT_TRUE(SynthesizeScene(options, &scene.dataset, &scene.truth, &error))
      << error;
  for (size_t i = 0; i < scene.dataset.samples.size(); ++i) {
    scene.dataset.samples[i].id = id_prefix + scene.dataset.samples[i].id;
    scene.truth.views[i].id = scene.dataset.samples[i].id;
  }
  return scene;
}

// The calibration of a scene: Refine from the truth (where the closed form
// would start it), its estimate and sigma_hat.
PlanProblem Calibrate(const Dataset& dataset, const SceneTruth& truth) {
  RefineOptions options;
  options.compute_covariance = false;
  RefineResult result;
  RefineSummary summary;
  EXPECT_TRUE(Refine(dataset, {truth.robot_side, truth.world_side}, options,
                     &result, &summary))
      << summary.message;
  PlanProblem problem;
  std::string error;
  EXPECT_TRUE(MakePlanProblem(dataset, result.robot_side, result.world_side,
                              summary.sigma_px, &problem, &error))
      << error;
  return problem;
}

// The largest rotation (deg) and translation (mm) std of the bound at the
// truth for `base` plus the candidate samples `added` (all from `scenes`).
std::pair<double, double> BoundAfter(const Scene& base, const Scene& pool,
                                     const std::vector<size_t>& added) {
  Dataset dataset = base.dataset;
  SceneTruth truth = base.truth;
  for (size_t i : added) {
    dataset.samples.push_back(pool.dataset.samples[i]);
    truth.views.push_back(pool.truth.views[i]);
  }
  CrlbOptions options;
  options.pixel_sigma = kPixelNoise;
  Eigen::Matrix<double, 12, 12> bound;
  std::string error;
  EXPECT_TRUE(CramerRaoBound(dataset, truth, options, &bound, &error))
      << error;
  double rotation = 0.0, translation = 0.0;
  for (int block = 0; block < 2; ++block) {
    for (int i = 0; i < 3; ++i) {
      rotation = std::max(rotation, std::sqrt(bound(6 * block + i,
                                                    6 * block + i)));
      translation = std::max(
          translation, std::sqrt(bound(6 * block + 3 + i, 6 * block + 3 + i)));
    }
  }
  return {rotation * 180.0 / M_PI, translation * 1e3};
}

class PlanSetupTest : public ::testing::TestWithParam<Setup> {};

// The inverse of the summed per-view information is the pixel-only bound.
TEST_P(PlanSetupTest, ViewInformationInvertsToTheCramerRaoBound) {
  const Scene scene = MakeScene(GetParam(), 8, 11);
  const std::vector<Eigen::Vector3d> points =
      CornersInTarget(*scene.dataset.target);
  std::vector<ViewCorners> views;
  for (size_t i = 0; i < scene.dataset.samples.size(); ++i) {
    ViewCorners v;
    v.base_from_flange = scene.truth.views[i].base_from_flange;
    for (const CornerObservation& c : scene.dataset.samples[i].corners) {
      v.corners_in_target.push_back(points[c.id]);
    }
    views.push_back(v);
  }
  std::vector<InformationMatrix> information;
  std::string error;
  ASSERT_TRUE(ViewInformation(GetParam(), scene.truth.camera,
                              scene.truth.robot_side, scene.truth.world_side,
                              views, kPixelNoise, &information, &error))
      << error;
  ASSERT_EQ(information.size(), views.size());
  InformationMatrix sum = InformationMatrix::Zero();
  for (const InformationMatrix& m : information) {
    EXPECT_LT((m - m.transpose()).norm(), 1e-9 * m.norm());
    sum += m;
  }
  CrlbOptions options;
  options.pixel_sigma = kPixelNoise;
  Eigen::Matrix<double, 12, 12> bound;
  ASSERT_TRUE(
      CramerRaoBound(scene.dataset, scene.truth, options, &bound, &error))
      << error;
  const Eigen::Matrix<double, 12, 12> inverse = sum.inverse();
  for (int i = 0; i < 12; ++i) {
    for (int k = 0; k < 12; ++k) {
      EXPECT_NEAR(inverse(i, k), bound(i, k),
                  1e-6 * std::sqrt(bound(i, i) * bound(k, k)))
          << "entry " << i << ", " << k;
    }
  }
}

// Issue 14: from 6 views and 60 candidates, the 5 planned views bring the
// largest translation std (the bound at the truth) to <= 0.75x the median
// of 20 random picks of 5, and the rotation std to no more than its median.
TEST_P(PlanSetupTest, PlannedViewsBeatRandomPicks) {
  const Scene base = MakeScene(GetParam(), 6, 3);
  const Scene pool = MakeScene(GetParam(), 60, 4, "c");
  // Both scenes share the cell (the unknowns depend on the options only).
  ASSERT_LT((base.truth.world_side.translation -
             pool.truth.world_side.translation).norm(), 1e-12);
  const PlanProblem problem = Calibrate(base.dataset, base.truth);

  std::vector<Sample> candidates;
  for (const Sample& s : pool.dataset.samples) {
    Sample c;
    c.id = s.id;
    c.joints = s.joints;
    candidates.push_back(c);
  }
  PlanOptions options;
  PlanResult plan;
  std::string error;
  ASSERT_TRUE(PlanNextViews(problem, candidates, options, &plan, &error))
      << error;
  ASSERT_EQ(plan.selected.size(), 5u);
  EXPECT_EQ(plan.usable, 60);
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < candidates.size(); ++i) index[candidates[i].id] = i;
  std::vector<size_t> planned;
  for (const PlannedView& v : plan.selected) planned.push_back(index.at(v.id));
  const auto [planned_rotation, planned_translation] =
      BoundAfter(base, pool, planned);

  constexpr int kPicks = 20;
  std::vector<double> rotations, translations;
  for (int pick = 0; pick < kPicks; ++pick) {
    std::vector<size_t> all(candidates.size());
    for (size_t i = 0; i < all.size(); ++i) all[i] = i;
    std::shuffle(all.begin(), all.end(), testing::Rng());
    all.resize(5);
    const auto [r, t] = BoundAfter(base, pool, all);
    rotations.push_back(r);
    translations.push_back(t);
  }
  EXPECT_LE(planned_translation, 0.75 * Median(translations));
  EXPECT_LE(planned_rotation, Median(rotations));
  // The predictions fall with every view and start from the current state.
  double previous = plan.current.criterion;
  for (const PlannedView& v : plan.selected) {
    EXPECT_LE(v.sigmas.criterion, previous);
    previous = v.sigmas.criterion;
  }
  // Predicted at the estimate with sigma_hat, the final std is close to the
  // bound at the truth.
  EXPECT_NEAR(plan.selected.back().sigmas.max_translation_std_mm,
              planned_translation, 0.3 * planned_translation);
}

// The report's suggestions: 3 views near the dataset's own, each lowering
// the predicted std; the bound at the truth after adding them confirms it.
TEST_P(PlanSetupTest, SuggestNextViewsLowersTheBound) {
  const Scene base = MakeScene(GetParam(), 6, 5);
  const PlanProblem problem = Calibrate(base.dataset, base.truth);
  PlanOptions options;
  options.count = 3;
  PlanResult plan;
  std::string error;
  ASSERT_TRUE(SuggestNextViews(problem, options, 7, &plan, &error)) << error;
  ASSERT_EQ(plan.selected.size(), 3u);
  ASSERT_FALSE(plan.notes.empty());
  EXPECT_THAT(plan.notes.front(), HasSubstr("neighbourhood"));
  // Adding views can only lower a predicted std, so "lower" alone could
  // not fail: three more views as informative as the average of the six
  // would scale the stds by sqrt(6 / 9); the suggested ones must do better
  // (measured: 0.63 eye_in_hand, 0.56 eye_to_hand).
  const double more_of_the_same = std::sqrt(6.0 / 9.0);
  EXPECT_LT(plan.selected.back().sigmas.criterion,
            more_of_the_same * plan.current.criterion);

  // The bound at the truth with the suggested views (their predicted
  // corners), poses as base_from_flange.
  const std::vector<Eigen::Vector3d> points =
      CornersInTarget(*base.dataset.target);
  Dataset dataset = base.dataset;
  SceneTruth truth = base.truth;
  for (Sample& s : dataset.samples) {
    Rigid3d pose;
    ASSERT_TRUE(SampleBaseFromFlange(base.dataset, s, &pose));
    s.base_from_flange = pose;
    s.joints.reset();
  }
  const auto bound_of = [&](const Dataset& d, const SceneTruth& t) {
    CrlbOptions crlb;
    crlb.pixel_sigma = kPixelNoise;
    Eigen::Matrix<double, 12, 12> bound;
    std::string message;
    EXPECT_TRUE(CramerRaoBound(d, t, crlb, &bound, &message)) << message;
    double worst = 0.0;
    for (int b = 0; b < 2; ++b) {
      for (int i = 3; i < 6; ++i) {
        worst = std::max(worst, std::sqrt(bound(6 * b + i, 6 * b + i)));
      }
    }
    return worst * 1e3;
  };
  const double before = bound_of(dataset, truth);
  for (const PlannedView& v : plan.selected) {
    std::vector<Eigen::Vector3d> seen;
    std::string reason;
    ASSERT_TRUE(PredictCorners(problem, v.base_from_flange, options, &seen,
                               &reason));
    Sample s;
    s.id = v.id;
    s.base_from_flange = v.base_from_flange;
    for (const Eigen::Vector3d& p : seen) {
      const int id = static_cast<int>(
          std::find(points.begin(), points.end(), p) - points.begin());
      s.corners.push_back({id, Eigen::Vector2d::Zero()});
    }
    dataset.samples.push_back(s);
    SceneView view;
    view.id = v.id;
    view.base_from_flange = v.base_from_flange;
    truth.views.push_back(view);
  }
  const double after = bound_of(dataset, truth);
  // The same at the truth (measured: 0.61 and 0.35).
  EXPECT_LT(after, more_of_the_same * before);
  EXPECT_NEAR(plan.selected.back().sigmas.max_translation_std_mm, after,
              0.3 * after);
}

INSTANTIATE_TEST_SUITE_P(Setups, PlanSetupTest,
                         ::testing::Values(Setup::kEyeInHand,
                                           Setup::kEyeToHand));

class PlanInputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = MakeScene(Setup::kEyeInHand, 6, 3);
    problem_ = Calibrate(base_.dataset, base_.truth);
  }
  // A candidate at the pose of the dataset's first view.
  Sample Near(const std::string& id) const {
    Sample c;
    c.id = id;
    c.base_from_flange = base_.truth.views[0].base_from_flange;
    return c;
  }
  Scene base_;
  PlanProblem problem_;
};

TEST_F(PlanInputTest, SkipsCandidatesThatWouldNotSeeTheTarget) {
  Sample behind = Near("behind");
  // The camera turned half round about its x axis: the target is behind.
  const Rigid3d& x = problem_.robot_side;
  Rigid3d flip;
  flip.rotation = Eigen::Quaterniond(ExpSO3(Eigen::Vector3d(M_PI, 0, 0)));
  behind.base_from_flange = *behind.base_from_flange * x * flip * x.Inverse();
  Sample aside = Near("aside");
  // The camera moved 3 m along its own x axis: the target leaves the image.
  Rigid3d shift;
  shift.translation = Eigen::Vector3d(3.0, 0.0, 0.0);
  aside.base_from_flange = *aside.base_from_flange * x * shift * x.Inverse();
  PlanOptions options;
  options.count = 1;
  PlanResult plan;
  std::string error;
  ASSERT_TRUE(PlanNextViews(problem_, {behind, Near("same"), aside}, options,
                            &plan, &error))
      << error;
  ASSERT_EQ(plan.selected.size(), 1u);
  EXPECT_EQ(plan.selected[0].id, "same");
  ASSERT_EQ(plan.skipped.size(), 2u);
  EXPECT_EQ(plan.skipped[0].id, "behind");
  EXPECT_THAT(plan.skipped[0].reason, HasSubstr("behind the camera"));
  EXPECT_EQ(plan.skipped[1].id, "aside");
  EXPECT_THAT(plan.skipped[1].reason, HasSubstr("outside the image"));
}

TEST_F(PlanInputTest, ShorterPlanWithANoteWhenTooFewCandidatesAreUsable) {
  PlanOptions options;
  options.count = 4;
  PlanResult plan;
  std::string error;
  ASSERT_TRUE(PlanNextViews(problem_, {Near("a"), Near("b")}, options, &plan,
                            &error))
      << error;
  EXPECT_EQ(plan.selected.size(), 2u);
  ASSERT_EQ(plan.notes.size(), 1u);
  EXPECT_THAT(plan.notes[0], HasSubstr("only 2 candidates"));
}

TEST_F(PlanInputTest, RefusesBadCandidatesAndOptions) {
  PlanOptions options;
  PlanResult plan;
  std::string error;
  Sample empty;
  empty.id = "c9";
  EXPECT_FALSE(PlanNextViews(problem_, {Near("a"), empty}, options, &plan,
                             &error));
  EXPECT_THAT(error, HasSubstr("\"c9\": no robot data"));
  EXPECT_FALSE(PlanNextViews(problem_, {Near(base_.dataset.samples[2].id)},
                             options, &plan, &error));
  EXPECT_THAT(error, HasSubstr("already used by a view of the dataset"));
  EXPECT_FALSE(
      PlanNextViews(problem_, {Near("a"), Near("a")}, options, &plan, &error));
  EXPECT_THAT(error, HasSubstr("\"a\": duplicate id"));
  Sample joints;
  joints.id = "j";
  joints.joints = std::vector<double>{0.0, 0.1};
  EXPECT_FALSE(PlanNextViews(problem_, {joints}, options, &plan, &error));
  EXPECT_THAT(error, HasSubstr("\"j\": expected 6 joints, got 2"));
  options.count = 0;
  EXPECT_FALSE(PlanNextViews(problem_, {Near("a")}, options, &plan, &error));
  EXPECT_THAT(error, HasSubstr("count: must be at least 1"));
}

TEST_F(PlanInputTest, SamplesWithinJointLimitsWhenGiven) {
  CandidateSampling sampling;
  sampling.samples = 5;
  sampling.max_attempts_per_sample = 2000;
  // Limits tight around the first view's joints: every sample stays inside.
  const std::vector<double> q = *base_.dataset.samples[0].joints;
  for (double v : q) sampling.joint_limits.push_back({v - 0.05, v + 0.05});
  std::vector<Sample> candidates;
  std::string how, error;
  ASSERT_TRUE(SampleCandidates(problem_, sampling, PlanOptions(), &candidates,
                               &how, &error))
      << error;
  EXPECT_THAT(how, HasSubstr("within the robot's limits"));
  ASSERT_EQ(candidates.size(), 5u);
  for (const Sample& c : candidates) {
    ASSERT_TRUE(c.joints.has_value());
    for (size_t j = 0; j < q.size(); ++j) {
      EXPECT_GE((*c.joints)[j], q[j] - 0.05);
      EXPECT_LE((*c.joints)[j], q[j] + 0.05);
    }
  }
  sampling.joint_limits.pop_back();
  EXPECT_FALSE(SampleCandidates(problem_, sampling, PlanOptions(),
                                &candidates, &how, &error));
  EXPECT_THAT(error, HasSubstr("one [lower, upper] per joint"));
}

}  // namespace
}  // namespace handeye
