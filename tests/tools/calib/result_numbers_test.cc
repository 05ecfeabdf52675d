// The numbers in a written result.yaml, read back as plain YAML (yaml-cpp,
// not the project's reader) and recomputed in the test: the deg / mm
// parameter rows from the SI covariance and the refined transform, one
// truth error from the refined matrix and the simulated truth, and one
// leave-one-out fold refitted here without its view and its held-out RMS
// reprojected by hand.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "core/rotation.h"
#include "io/formats/result_io.h"
#include "refine/refinement.h"
#include "tests/tools/calib/calib_test_util.h"
#include "tools/calib/calibrate.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using testing::HandSumSquares;
using testing::SimulatedDataset;

constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix4d MatrixOf(const YAML::Node& node) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = node[r][c].as<double>();
  }
  return m;
}

Rigid3d RigidOf(const YAML::Node& node) {
  const Eigen::Matrix4d m = MatrixOf(node);
  return Rigid3d::FromRotationTranslation(m.topLeftCorner<3, 3>(),
                                          m.topRightCorner<3, 1>());
}

// The rotation angle of a 3x3 matrix R^T Q, from its trace (deg).
double AngleDeg(const Eigen::Matrix3d& r, const Eigen::Matrix3d& q) {
  const double c = 0.5 * ((r.transpose() * q).trace() - 1.0);
  return std::acos(std::max(-1.0, std::min(1.0, c))) * 180.0 / kPi;
}

class ResultNumbers : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dataset_ = new Dataset(SimulatedDataset(8, 0.3, 21));
    out_ = new CalibrateOutput;
    std::string error;
    ASSERT_TRUE(Calibrate(CalibrateOptions(), *dataset_, out_, &error))
        << error;
    path_ = new fs::path(fs::temp_directory_path() /
                         ("handeye_result_numbers_" +
                          std::to_string(::getpid()) + ".yaml"));
    ASSERT_TRUE(WriteResult(out_->result, path_->string(), &error)) << error;
    yaml_ = new YAML::Node(YAML::LoadFile(path_->string()));
  }
  static void TearDownTestSuite() {
    fs::remove(*path_);
    delete dataset_;
    delete out_;
    delete path_;
    delete yaml_;
  }
  void SetUp() override { ASSERT_NE(yaml_, nullptr); }

  static Dataset* dataset_;
  static CalibrateOutput* out_;
  static fs::path* path_;
  static YAML::Node* yaml_;
};

Dataset* ResultNumbers::dataset_ = nullptr;
CalibrateOutput* ResultNumbers::out_ = nullptr;
fs::path* ResultNumbers::path_ = nullptr;
YAML::Node* ResultNumbers::yaml_ = nullptr;

TEST_F(ResultNumbers, ParameterRowsAreTheSiCovarianceInDegreesAndMillimetres) {
  const YAML::Node& u = (*yaml_)["uncertainty"];
  const YAML::Node& labels = u["covariance"]["labels"];
  const YAML::Node& matrix = u["covariance"]["matrix"];
  ASSERT_TRUE(labels.IsSequence());
  ASSERT_EQ(matrix.size(), labels.size());
  std::map<std::string, int> index;
  for (size_t k = 0; k < labels.size(); ++k) {
    index[labels[k].as<std::string>()] = static_cast<int>(k);
    ASSERT_EQ(matrix[k].size(), labels.size());
  }
  const YAML::Node& rows = u["parameters"];
  ASSERT_GE(rows.size(), 12u);
  int checked = 0;
  for (const YAML::Node& row : rows) {
    const std::string name = row["name"].as<std::string>();
    SCOPED_TRACE(name);
    ASSERT_EQ(index.count(name), 1u);
    const int k = index[name];
    // The covariance is symmetric (to its last digits).
    for (size_t j = 0; j < labels.size(); ++j) {
      const double kj = matrix[k][j].as<double>();
      EXPECT_NEAR(kj, matrix[j][k].as<double>(), 1e-12 * std::abs(kj));
    }
    const size_t dot = name.rfind('.');
    const std::string transform = name.substr(0, dot);
    const char kind = name[dot + 1];  // 'r' or 't'
    const int axis = name[dot + 2] - 'x';
    if (transform != "flange_from_camera" && transform != "base_from_target") {
      continue;
    }
    // SI -> deg for the rotation vector, -> mm for the translation.
    const double scale = kind == 'r' ? 180.0 / kPi : 1e3;
    EXPECT_EQ(row["unit"].as<std::string>(), kind == 'r' ? "deg" : "mm");
    const double expected_std =
        std::sqrt(matrix[k][k].as<double>()) * scale;
    EXPECT_NEAR(row["std"].as<double>(), expected_std, 1e-9 * expected_std);
    // The value: the refined transform's rotation vector or translation.
    const YAML::Node& pose = (*yaml_)["refined"][transform];
    const double si = kind == 'r' ? pose["rotvec"][axis].as<double>()
                                  : pose["t"][axis].as<double>();
    EXPECT_NEAR(row["value"].as<double>(), si * scale, 1e-9);
    ++checked;
  }
  EXPECT_EQ(checked, 12);
}

TEST_F(ResultNumbers, RefinedTruthErrorIsTheRefinedMatrixAgainstTheTruth) {
  const GroundTruth& truth = *dataset_->ground_truth;
  const YAML::Node& methods = (*yaml_)["report"]["methods"];
  ASSERT_TRUE(methods.IsSequence());
  YAML::Node refined_row;
  for (const YAML::Node& m : methods) {
    if (m["method"].as<std::string>() == "refined") refined_row = m;
  }
  ASSERT_TRUE(refined_row.IsMap());
  const struct {
    const char* name;
    Rigid3d truth;
  } sides[] = {{"flange_from_camera", truth.robot_side},
               {"base_from_target", truth.world_side}};
  for (const auto& side : sides) {
    SCOPED_TRACE(side.name);
    const Rigid3d estimate = RigidOf((*yaml_)["refined"][side.name]["matrix"]);
    const YAML::Node& e = refined_row["truth_error"][side.name];
    const double rotation_deg =
        AngleDeg(estimate.RotationMatrix(), side.truth.RotationMatrix());
    const double translation_mm =
        1e3 * (estimate.translation - side.truth.translation).norm();
    // Noise keeps both away from zero; the file gives them to ~1e-12.
    EXPECT_GT(rotation_deg, 1e-4);
    EXPECT_GT(translation_mm, 1e-3);
    EXPECT_NEAR(e["rotation_deg"].as<double>(), rotation_deg, 1e-7);
    EXPECT_NEAR(e["translation_mm"].as<double>(), translation_mm, 1e-7);
  }
}

TEST_F(ResultNumbers, OneLeaveOneOutFoldRefittedWithoutItsView) {
  const YAML::Node& folds = (*yaml_)["report"]["leave_one_out"];
  ASSERT_EQ(folds.size(), 8u);
  const YAML::Node& fold = folds[2];
  const std::string id = fold["id"].as<std::string>();
  EXPECT_EQ(id, "003");

  // The fold: every sample but the held-out one, refined as calibrate's
  // leave-one-out refines (its options, no covariance, Huber), from the
  // truth (the minimum does not depend on the start).
  Dataset used = *dataset_;
  used.samples.clear();
  const Sample* held = nullptr;
  for (const Sample& s : dataset_->samples) {
    if (s.id == id) {
      held = &s;
    } else {
      used.samples.push_back(s);
    }
  }
  ASSERT_NE(held, nullptr);
  ASSERT_EQ(used.samples.size(), 7u);
  RefineOptions options;
  options.compute_covariance = false;
  RefineResult refit;
  RefineSummary summary;
  ASSERT_TRUE(Refine(used,
                     RefineInput{dataset_->ground_truth->robot_side,
                                 dataset_->ground_truth->world_side},
                     options, &refit, &summary))
      << summary.message;
  // The held-out view through the fold's answer and its measured robot
  // pose: the RMS of the corner residual norms.
  int count = 0;
  const double sum = HandSumSquares(*dataset_, *held, refit.robot_side,
                                    refit.world_side, &count);
  ASSERT_EQ(count, 54);
  const double rms = std::sqrt(sum / count);
  // Measured: 7e-7 relative apart (the two starts converge to one minimum
  // within the solver tolerance).
  EXPECT_NEAR(fold["refined_rms_px"].as<double>(), rms, 1e-5 * rms);

  // The full fit predicts that view otherwise, by far more than the
  // tolerance above: the check tells a fold from the full fit.
  int full_count = 0;
  const double full_rms = std::sqrt(
      HandSumSquares(*dataset_, *held, out_->result.refined->robot_side,
                     out_->result.refined->world_side, &full_count) /
      full_count);
  EXPECT_GT(std::abs(full_rms - rms), 1e-3 * rms) << full_rms << " " << rms;
}

}  // namespace
}  // namespace handeye
