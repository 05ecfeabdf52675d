// The rejection between the robust and the plain solve
// (refine/internal/outlier_thresholds.h, outlier_rejection.h) at its
// boundary. The limits are derived here from the rule's statistics, with
// k = 3 (RefineOptions' default) and the floors written out, not read from
// the code:
//   corner: k sqrt(2) sigma, sigma = median corner norm / sqrt(2 ln 2) (the
//     median of a 2-D Gaussian's norm), floored at 0.05 px;
//   view: median + k spread over the views' medians, spread = max(1.4826
//     MAD, 0.1 median, 0.05 px);
//   pose pair: k sqrt(3) sigma, sigma = median norm / 1.538 (a 3-D
//     Gaussian's), floored at 0.01 deg and 0.1 mm.
// Boundary tests: every clean error has exactly the norm of the rule's
// median (random directions), so the rule's sigma is known and the limit
// L with it; outliers at 0.6 L must be kept and at 1.5 L, 4 L and 8 L
// rejected. A limit moved by a factor 2 either way (or 3, or 10) keeps a
// 1.5 L outlier or rejects a 0.6 L one. Then the false-rejection rate on
// Gaussian data: the tail of the norm above the limit (exp(-k^2) for a
// corner), which a limit halved multiplies by about 1000.
#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/rotation.h"
#include "refine/refinement.h"
#include "tests/refine/refine_test_util.h"
#include "tests/stat_windows.h"

namespace handeye {
namespace {

using testing::GaussianVector;
using testing::PerturbedStart;
using testing::Uniform;

constexpr double kDeg = M_PI / 180.0;
constexpr double kK = 3.0;  // RefineOptions::outlier_k's default
constexpr double kCornerFloorPx = 0.05;
constexpr double kPoseFloorDeg = 0.01;
constexpr double kPoseFloorMm = 0.1;
// The multiples of the limit an outlier is put at, and whether it is kept.
constexpr double kMultiples[] = {0.6, 1.5, 4.0, 8.0};
bool KeptAt(double multiple) { return multiple < 1.0; }

// The median of the norm of a d-dimensional N(0, I) vector.
double MedianNorm(int d) {
  return std::sqrt(testing::ChiSquareQuantile(0.5, d));
}

Eigen::Vector2d RandomDirection2() {
  const double a = Uniform(0.0, 2.0 * M_PI);
  return Eigen::Vector2d(std::cos(a), std::sin(a));
}
Eigen::Vector3d RandomDirection3() { return GaussianVector(1.0).normalized(); }

// --- Corners and views ---------------------------------------------------

class CornerBoundaryTest : public ::testing::TestWithParam<double> {};

// sigma 0.15 px: the view spread is the 0.05 px floor; 1 px: 0.1 median.
TEST_P(CornerBoundaryTest, OutliersAroundTheLimitsAreKeptOrRejected) {
  const double sigma = GetParam();
  Dataset dataset;
  SceneTruth truth;
  testing::MakeScene(Setup::kEyeInHand, 12, /*use_joints=*/false, &dataset,
                     &truth, /*seed=*/53);
  ASSERT_EQ(dataset.samples.size(), 12u);
  const double rho = sigma * MedianNorm(2);  // every clean corner's error
  const double corner_limit = std::max(kK * std::sqrt(2.0) * sigma,
                                       kCornerFloorPx);
  const double spread = std::max(0.1 * rho, kCornerFloorPx);
  const double view_excess = kK * spread;  // view limit = rho + this
  const int kept_view = 2, rejected_view = 5;
  std::set<std::pair<std::string, int>> expect_rejected;
  std::vector<std::pair<std::string, int>> expect_kept;
  int outlier = 0;
  for (size_t v = 0; v < dataset.samples.size(); ++v) {
    Sample& s = dataset.samples[v];
    double norm = rho;
    if (static_cast<int>(v) == kept_view) norm = rho + 0.6 * view_excess;
    if (static_cast<int>(v) == rejected_view) norm = rho + 1.5 * view_excess;
    // Two outliers per clean view (corners 7 and 31), the multiples in
    // turn.
    for (size_t i = 0; i < s.corners.size(); ++i) {
      CornerObservation& c = s.corners[i];
      double error = norm;
      if (norm == rho && (i == 7 || i == 31)) {
        const double m = kMultiples[outlier++ % 4];
        error = m * corner_limit;
        if (KeptAt(m)) {
          expect_kept.emplace_back(s.id, c.id);
        } else {
          expect_rejected.insert({s.id, c.id});
        }
      }
      c.uv += error * RandomDirection2();
    }
  }
  RefineOptions options;
  options.robot_noise = RobotNoise::kNone;
  RefineResult result;
  RefineSummary summary;
  ASSERT_TRUE(Refine(dataset, PerturbedStart(truth, 0.5 * kDeg, 0.005),
                     options, &result, &summary))
      << summary.message;
  std::string views;
  for (const RejectedView& v : summary.rejected_views) {
    views += v.sample_id + ": " + v.reason + "; ";
  }
  ASSERT_EQ(summary.rejected_views.size(), 1u)
      << views << "(view limit " << rho + view_excess << " px)";
  EXPECT_EQ(summary.rejected_views[0].sample_id,
            dataset.samples[rejected_view].id);
  std::set<std::pair<std::string, int>> rejected;
  for (const RejectedCorner& c : summary.rejected_corners) {
    rejected.insert({c.sample_id, c.corner_id});
    EXPECT_TRUE(expect_rejected.count({c.sample_id, c.corner_id}))
        << c.sample_id << "/" << c.corner_id << ": " << c.reason
        << " (limit " << corner_limit << " px)";
  }
  for (const auto& id : expect_rejected) {
    EXPECT_TRUE(rejected.count(id))
        << id.first << "/" << id.second << " kept (limit " << corner_limit
        << " px)";
  }
  EXPECT_EQ(expect_kept.size(), 5u);
}

INSTANTIATE_TEST_SUITE_P(Sigmas, CornerBoundaryTest,
                         ::testing::Values(0.15, 1.0));

// Gaussian corners (0.3 px), no outlier: a corner is rejected when its norm
// exceeds k sqrt(2) sigma, probability exp(-k^2) = 1.2e-4 (a limit halved:
// exp(-k^2 / 4) = 0.105); a view practically never (its median is 4
// standard deviations below the view limit).
TEST(RejectionRateTest, CleanCornersAreRarelyRejected) {
  Dataset truth_dataset;
  SceneTruth truth;
  testing::MakeScene(Setup::kEyeInHand, 12, /*use_joints=*/false,
                     &truth_dataset, &truth, /*seed=*/59);
  RefineOptions options;
  options.robot_noise = RobotNoise::kNone;
  const int runs = 3;
  int corners = 0, rejected = 0, views = 0;
  for (int r = 0; r < runs; ++r) {
    Dataset dataset = truth_dataset;
    testing::AddPixelNoise(0.3, &dataset);
    RefineResult result;
    RefineSummary summary;
    ASSERT_TRUE(Refine(dataset, PerturbedStart(truth, 0.5 * kDeg, 0.005),
                       options, &result, &summary));
    for (const Sample& s : dataset.samples) corners += s.corners.size();
    rejected += summary.rejected_corners.size();
    views += summary.rejected_views.size();
  }
  const testing::Window window =
      testing::BinomialCountWindow(corners, std::exp(-kK * kK));
  EXPECT_TRUE(window.Contains(rejected))
      << rejected << " of " << corners << " " << window;
  EXPECT_EQ(views, 0);
}

// --- Pose pairs ----------------------------------------------------------

struct PoseCase {
  double sigma_deg;  // per axis
  double sigma_mm;
};

class PoseBoundaryTest : public ::testing::TestWithParam<PoseCase> {};

// 80 pose-only samples; every clean pair's rotation and translation error
// has the 3-D median norm 1.538 sigma. Two outliers at each multiple of the
// rotation limit and two of the translation limit.
TEST_P(PoseBoundaryTest, OutlierPairsAroundTheLimitAreKeptOrRejected) {
  const PoseCase c = GetParam();
  Dataset dataset;
  SceneTruth truth;
  testing::MakeScene(Setup::kEyeInHand, 80, /*use_joints=*/false, &dataset,
                     &truth, /*seed=*/61);
  ASSERT_EQ(dataset.samples.size(), 80u);
  const double limit_deg =
      std::max(kK * std::sqrt(3.0) * c.sigma_deg, kPoseFloorDeg);
  const double limit_mm =
      std::max(kK * std::sqrt(3.0) * c.sigma_mm, kPoseFloorMm);
  std::set<std::string> expect_rejected;
  for (size_t i = 0; i < dataset.samples.size(); ++i) {
    Sample& s = dataset.samples[i];
    s.corners.clear();
    double rot_deg = c.sigma_deg * MedianNorm(3);
    double trans_mm = c.sigma_mm * MedianNorm(3);
    // Samples 3, 8, 13, ...: outliers, rotation then translation, the
    // multiples in turn (16 of them).
    if (i % 5 == 3 && i < 80) {
      const int j = static_cast<int>(i / 5);
      const double m = kMultiples[j % 4];
      ((j / 4) % 2 == 0 ? rot_deg : trans_mm) =
          m * ((j / 4) % 2 == 0 ? limit_deg : limit_mm);
      if (!KeptAt(m)) expect_rejected.insert(s.id);
    }
    const Rigid3d& exact = truth.views[i].camera_from_target;
    s.camera_from_target = Rigid3d::FromRotationTranslation(
        exact.RotationMatrix() * ExpSO3(rot_deg * kDeg * RandomDirection3()),
        exact.translation + 1e-3 * trans_mm * RandomDirection3());
  }
  ASSERT_EQ(expect_rejected.size(), 12u);
  RefineResult result;
  RefineSummary summary;
  ASSERT_TRUE(Refine(dataset, PerturbedStart(truth, 0.5 * kDeg, 0.005),
                     RefineOptions(), &result, &summary))
      << summary.message;
  std::set<std::string> rejected;
  for (const RejectedView& v : summary.rejected_views) {
    rejected.insert(v.sample_id);
    EXPECT_TRUE(expect_rejected.count(v.sample_id))
        << v.sample_id << ": " << v.reason << " (limits " << limit_deg
        << " deg, " << limit_mm << " mm)";
  }
  for (const std::string& id : expect_rejected) {
    EXPECT_TRUE(rejected.count(id)) << id << " kept (limits " << limit_deg
                                    << " deg, " << limit_mm << " mm)";
  }
}

// 0.05 deg / 0.5 mm: the limits are k sqrt(3) sigma; 0.0005 deg / 0.005
// mm: the floors.
INSTANTIATE_TEST_SUITE_P(Noise, PoseBoundaryTest,
                         ::testing::Values(PoseCase{0.05, 0.5},
                                           PoseCase{0.0005, 0.005}));

// Gaussian pose errors (0.05 deg, 0.5 mm per axis): a pair is rejected when
// either norm exceeds k sqrt(3) sigma, P(chi2_3 > 27) = 5.9e-6 each (a
// limit halved: P(chi2_3 > 6.75) = 0.080 each).
TEST(RejectionRateTest, CleanPosePairsAreRarelyRejected) {
  Dataset truth_dataset;
  SceneTruth truth;
  testing::MakeScene(Setup::kEyeInHand, 80, /*use_joints=*/false,
                     &truth_dataset, &truth, /*seed=*/67);
  const int runs = 2;
  int pairs = 0, rejected = 0;
  for (int r = 0; r < runs; ++r) {
    Dataset dataset = truth_dataset;
    for (size_t i = 0; i < dataset.samples.size(); ++i) {
      Sample& s = dataset.samples[i];
      s.corners.clear();
      const Rigid3d& exact = truth.views[i].camera_from_target;
      s.camera_from_target = Rigid3d::FromRotationTranslation(
          exact.RotationMatrix() * ExpSO3(GaussianVector(0.05 * kDeg)),
          exact.translation + GaussianVector(0.5e-3));
    }
    RefineResult result;
    RefineSummary summary;
    ASSERT_TRUE(Refine(dataset, PerturbedStart(truth, 0.5 * kDeg, 0.005),
                       RefineOptions(), &result, &summary));
    pairs += dataset.samples.size();
    rejected += summary.rejected_views.size();
  }
  const double tail = 1.0 - testing::ChiSquareCdf(kK * kK * 3.0, 3);
  const testing::Window window =
      testing::BinomialCountWindow(pairs, 1.0 - (1.0 - tail) * (1.0 - tail));
  EXPECT_TRUE(window.Contains(rejected))
      << rejected << " of " << pairs << " " << window;
}

}  // namespace
}  // namespace handeye
