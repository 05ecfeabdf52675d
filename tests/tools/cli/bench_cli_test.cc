// `handeye bench` as a user runs it, in tiny configurations: the JSON rows
// and their keys, noise-free exactness of every closed form and of OpenCV's
// solvers in both setups (which checks the OpenCV pose conventions), and a
// refinement whose error is of the size of the Cramer-Rao bound.

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "tests/stat_windows.h"
#include "tests/tools/cli/cli_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;

using handeye::testing::RunResult;

// Runs `handeye bench ARGS` in the test's own directory.
class BenchCli : public testing::CliTest {
 protected:
  BenchCli() : CliTest("bench") {}
  RunResult Run(const std::string& args) const {
    return CliTest::Run("bench " + args);
  }
};

const char* const kClosedForms[] = {"dq_two_step", "quat_two_step",
                                    "dq_one_step", "li", "shah"};
const char* const kOpenCv[] = {"shah",    "li",      "park",      "tsai",
                               "horaud", "andreff", "daniilidis"};
const char* const kComponents[] = {"x_rot_deg", "x_trans_mm", "y_rot_deg",
                                   "y_trans_mm"};

TEST_F(BenchCli, AccuracyRowsNoiseFreeExactAndRefinementNearTheBound) {
  const RunResult r = Run(
      "--accuracy --json --trials=3 --setups=eye_in_hand,eye_to_hand "
      "--view_counts=10 --noise=0,0.3 --robot_error=off --threads=2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const YAML::Node doc = YAML::Load(r.out);
  ASSERT_TRUE(doc["rows"].IsSequence()) << r.out;
  EXPECT_TRUE(doc["machine"]["nproc"].IsScalar());

  std::set<std::string> expected;
  for (const char* m : kClosedForms) expected.insert(std::string("closed_form/") + m);
  for (const char* m : kOpenCv) expected.insert(std::string("opencv/") + m);
  expected.insert("refined");
  expected.insert("crlb");

  // (setup, noise) -> the names seen.
  std::map<std::pair<std::string, double>, std::set<std::string>> seen;
  int noisy_refined = 0;
  std::map<std::pair<std::string, double>, YAML::Node> bounds;
  std::vector<YAML::Node> noisy_rows;
  for (const YAML::Node& row : doc["rows"]) {
    const std::string name = row["name"].as<std::string>();
    const std::string setup = row["setup"].as<std::string>();
    const double noise = row["pixel_noise"].as<double>();
    seen[{setup, noise}].insert(name);
    EXPECT_EQ(row["views"].as<int>(), 10);
    EXPECT_FALSE(row["robot_error"].as<bool>());
    EXPECT_EQ(row["trials"].as<int>() + row["failures"].as<int>(), 3) << name;
    for (const char* key : {"nees_mean", "coverage95", "axyb_residual_rot_deg",
                            "axyb_residual_trans_mm"}) {
      EXPECT_TRUE(row[key].IsDefined()) << name << " " << key;
    }
    for (const char* key : kComponents) {
      ASSERT_TRUE(row["rmse"][key].IsScalar()) << name << " " << key;
      ASSERT_TRUE(row["crlb_ratio"][key].IsDefined()) << name << " " << key;
    }
    const bool solver = name.rfind("closed_form/", 0) == 0 ||
                        name.rfind("opencv/", 0) == 0;
    if (noise == 0.0 && solver) {
      // Without noise every method recovers the truth.
      EXPECT_EQ(row["failures"].as<int>(), 0) << setup << " " << name;
      for (const char* key : kComponents) {
        EXPECT_LT(row["rmse"][key].as<double>(), 1e-5)
            << setup << " " << name << " " << key;
      }
      EXPECT_LT(row["axyb_residual_trans_mm"].as<double>(), 1e-5) << name;
      EXPECT_TRUE(row["crlb_ratio"]["x_rot_deg"].IsNull()) << name;
    }
    if (noise > 0.0 && name == "refined") {
      ++noisy_refined;
      EXPECT_EQ(row["failures"].as<int>(), 0);
      for (const char* key : kComponents) {
        const double rmse = row["rmse"][key].as<double>();
        const double ratio = row["crlb_ratio"][key].as<double>();
        EXPECT_TRUE(std::isfinite(rmse)) << setup << " " << key;
        EXPECT_GT(rmse, 0.0) << setup << " " << key;
        // RMS of 3 draws against the bound's sqrt(E|e|^2): within a factor
        // of 3 for an efficient estimator (a wrong bound or a biased
        // estimate is off by far more).
        EXPECT_GT(ratio, 1.0 / 3.0) << setup << " " << key;
        EXPECT_LT(ratio, 3.0) << setup << " " << key;
      }
      // The mean of 3 trials' 12-dof NEES: 3 * mean is chi2(36) when the
      // covariance is right; the two setups' rows share the false-alarm
      // rate. A sigma 2x too small (NEES x4) or too large (/4) is outside.
      const double nees = row["nees_mean"].as<double>();
      const testing::Window window =
          testing::MeanChiSquareWindow(12, 3, testing::kFalseAlarmRate / 2);
      EXPECT_TRUE(window.Contains(nees)) << setup << ": " << nees << " not in "
                                         << window;
    }
    if (name == "crlb" && noise > 0.0) {
      EXPECT_GT(row["rmse"]["x_trans_mm"].as<double>(), 0.0);
      bounds[{setup, noise}] = row;
    }
    if (noise > 0.0) noisy_rows.push_back(row);
  }
  EXPECT_EQ(noisy_refined, 2);
  // Every noisy row's crlb_ratio is its RMSE over the bound of its setup
  // (the crlb row's own ratio, which the bench sets to 1, included).
  ASSERT_EQ(bounds.size(), 2u);
  for (const YAML::Node& row : noisy_rows) {
    const std::string name = row["name"].as<std::string>();
    const YAML::Node& bound = bounds[{row["setup"].as<std::string>(),
                                      row["pixel_noise"].as<double>()}];
    if (row["failures"].as<int>() > 0) continue;
    for (const char* key : kComponents) {
      const double expected_ratio =
          row["rmse"][key].as<double>() / bound["rmse"][key].as<double>();
      EXPECT_NEAR(row["crlb_ratio"][key].as<double>(), expected_ratio,
                  5e-5 * expected_ratio)  // six digits in the JSON
          << name << " " << key;
    }
  }
  ASSERT_EQ(seen.size(), 4u);
  for (const auto& [key, names] : seen) {
    EXPECT_EQ(names, expected) << key.first << " " << key.second;
  }
}

// With robot error: the joint-correction and DH rows, and the two bounds.
// The bound that also estimates the DH offsets can only be larger than the
// bound with the arm known, in every component.
TEST_F(BenchCli, RobotErrorRowsAndTheirBounds) {
  const RunResult r = Run(
      "--accuracy --json --robot_error_trials=2 --setups=eye_in_hand "
      "--view_counts=10 --noise=0.3 --robot_error=on --threads=2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const YAML::Node doc = YAML::Load(r.out);
  ASSERT_TRUE(doc["rows"].IsSequence()) << r.out;
  std::set<std::string> expected;
  for (const char* m : kClosedForms) {
    expected.insert(std::string("closed_form/") + m);
  }
  for (const char* m : kOpenCv) expected.insert(std::string("opencv/") + m);
  for (const char* m :
       {"refined", "refined_joints", "refined_dh", "crlb", "crlb_dh"}) {
    expected.insert(m);
  }
  std::set<std::string> seen;
  for (const YAML::Node& row : doc["rows"]) {
    const std::string name = row["name"].as<std::string>();
    seen.insert(name);
    EXPECT_TRUE(row["robot_error"].as<bool>());
    EXPECT_EQ(row["trials"].as<int>() + row["failures"].as<int>(), 2) << name;
    if (name == "crlb_dh") {
      for (const char* key : kComponents) {
        EXPECT_GT(row["rmse"][key].as<double>(), 0.0) << key;
        EXPECT_GE(row["crlb_ratio"][key].as<double>(), 1.0 - 1e-9) << key;
      }
    }
    if (name == "refined_joints" || name == "refined_dh") {
      EXPECT_EQ(row["failures"].as<int>(), 0) << name;
      EXPECT_GT(row["nees_mean"].as<double>(), 0.0) << name;
    }
    if (name == "refined_dh") {
      for (const char* key : kComponents) {
        EXPECT_GT(row["rmse_vs_identifiable"][key].as<double>(), 0.0) << key;
        EXPECT_GT(row["identifiable_crlb_dh_ratio"][key].as<double>(), 0.0)
            << key;
      }
      EXPECT_GT(row["nees_vs_identifiable"].as<double>(), 0.0);
    } else {
      EXPECT_FALSE(row["rmse_vs_identifiable"].IsDefined()) << name;
    }
  }
  EXPECT_EQ(seen, expected);
}

TEST_F(BenchCli, SpeedRowsAndAbsentRealDataIsANote) {
  const std::string missing = Path("no_datasets_here");
  const RunResult r = Run("--speed --json --sizes=10 --refine_views=10 "
                          "--repeats=2 --real_data=" + missing);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const YAML::Node doc = YAML::Load(r.out);
  ASSERT_TRUE(doc["rows"].IsSequence()) << r.out;
  std::set<std::string> expected;
  for (const char* m : kClosedForms) expected.insert(std::string("closed_form/") + m);
  for (const char* m : kOpenCv) expected.insert(std::string("opencv/") + m);
  for (const char* m : {"refine/xy", "refine/xy_noise", "refine/xy_dh",
                        "refine/xy_intrinsics",
                        "covariance", "detect/image", "calibrate/total",
                        "diagnose/total"}) {
    expected.insert(m);
  }
  std::set<std::string> seen;
  for (const YAML::Node& row : doc["rows"]) {
    const std::string name = row["name"].as<std::string>();
    seen.insert(name);
    const double median = row["median_us"].as<double>();
    EXPECT_GE(median, row["min_us"].as<double>()) << name;
    EXPECT_LE(median, row["max_us"].as<double>()) << name;
    EXPECT_GE(row["min_us"].as<double>(), 0.0) << name;
    if (name.rfind("closed_form/", 0) == 0 || name.rfind("opencv/", 0) == 0) {
      EXPECT_EQ(row["n"].as<int>(), 10) << name;
      EXPECT_GT(row["speedup_vs_opencv_shah"].as<double>(), 0.0) << name;
    }
    if (name.rfind("refine/", 0) == 0 || name == "covariance") {
      EXPECT_EQ(row["views"].as<int>(), 10) << name;
    }
    if (name != "covariance") EXPECT_GT(median, 0.0) << name;
  }
  EXPECT_EQ(seen, expected);
  std::string notes;
  for (const YAML::Node& note : doc["notes"]) notes += note.as<std::string>();
  EXPECT_THAT(notes, HasSubstr("not found: skipped"));
}

TEST_F(BenchCli, BadValuesAreRefusedWithExitCode2) {
  RunResult r = Run("--accuracy --robot_error=sometimes");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--robot_error"));
  r = Run("--accuracy --view_counts=10,many");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("invalid value 'many' in flag --view_counts"));
  r = Run("--accuracy --setups=eye_on_hand");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown setup 'eye_on_hand'"));
}

}  // namespace
}  // namespace handeye
