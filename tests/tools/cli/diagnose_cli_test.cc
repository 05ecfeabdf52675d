// handeye diagnose as a user runs it: a simulated dataset spoiled here
// (robot poses inverted), diagnose.yaml's fields, the console's fix,
// --write_fixed giving back the true poses, and calibrate refusing the
// spoiled set with code 3 and the same fix.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "core/axyb_mapping.h"
#include "io/formats/dataset_io.h"
#include "tests/tools/cli/cli_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;

class DiagnoseCliTest : public testing::CliTest {
 protected:
  DiagnoseCliTest() : CliTest("diagnose_cli") {}
};

TEST_F(DiagnoseCliTest, InvertedRobotPosesNamedAndFixed) {
  ASSERT_EQ(Run("simulate --out=" + Path("sim") +
                " --robot=none --views=12 --seed=3")
                .exit_code,
            0);
  Dataset clean;
  std::string error;
  ASSERT_TRUE(ReadDataset(Path("sim/dataset.yaml"), &clean, nullptr, &error))
      << error;
  Dataset spoiled = clean;
  for (Sample& s : spoiled.samples) {
    s.base_from_flange = s.base_from_flange->Inverse();
  }
  ASSERT_TRUE(WriteDataset(spoiled, Path("spoiled.yaml"), &error)) << error;

  const testing::RunResult clean_run =
      Run("diagnose --dataset=" + Path("sim/dataset.yaml") + " --out=" +
          Path("clean"));
  ASSERT_EQ(clean_run.exit_code, 0) << clean_run.err;
  EXPECT_THAT(clean_run.out, HasSubstr("fix: none"));
  EXPECT_EQ(YAML::LoadFile(Path("clean/diagnose.yaml"))["as_given_rank"]
                .as<int>(),
            1);

  const testing::RunResult r =
      Run("diagnose --dataset=" + Path("spoiled.yaml") + " --out=" +
          Path("out") + " --write_fixed=" + Path("fixed"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("fix: the robot poses are flange_from_base"));
  EXPECT_THAT(r.out, HasSubstr("setup: eye_to_hand"));
  const YAML::Node d = YAML::LoadFile(Path("out/diagnose.yaml"));
  EXPECT_EQ(d["format"].as<std::string>(), "handeye-diagnose/1");
  EXPECT_EQ(d["dataset"]["path"].as<std::string>(), Path("spoiled.yaml"));
  EXPECT_EQ(d["dataset"]["sha256"].as<std::string>().size(), 64u);
  EXPECT_GT(d["as_given_rank"].as<int>(), 1);
  const YAML::Node best = d["interpretations"][0];
  EXPECT_EQ(best["robot_poses"].as<std::string>(), "inverted");
  EXPECT_EQ(best["setup"].as<std::string>(), "eye_in_hand");
  EXPECT_TRUE(best["consistent"].as<bool>());
  bool swapped = false;
  for (const YAML::Node& e : best["equivalent"]) {
    swapped |= e["robot_poses"].as<std::string>() == "as_given" &&
               e["setup"].as<std::string>() == "eye_to_hand" &&
               e["robot_length_scale"].as<double>() == 1.0;
  }
  EXPECT_TRUE(swapped);
  // Every interpretation is listed with its residuals, as_given too.
  bool as_given = false;
  for (const YAML::Node& row : d["interpretations"]) {
    as_given |= row["rank"].as<int>() == d["as_given_rank"].as<int>() &&
                row["robot_poses"].as<std::string>() == "as_given" &&
                row["setup"].as<std::string>() == "eye_in_hand" &&
                row["robot_length_scale"].as<double>() == 1.0 &&
                row["camera_length_scale"].as<double>() == 1.0;
    EXPECT_TRUE(row["rotation_residual_deg"]);
  }
  EXPECT_TRUE(as_given);
  EXPECT_THAT(d["fix"].as<std::string>(), HasSubstr("flange_from_base"));

  // The fixed dataset says so and carries the true robot poses.
  const std::string fixed_text = testing::ReadAll(Path("fixed/dataset.yaml"));
  EXPECT_THAT(fixed_text, HasSubstr("# with its best interpretation applied"));
  Dataset fixed;
  ASSERT_TRUE(ReadDataset(Path("fixed/dataset.yaml"), &fixed, nullptr, &error))
      << error;
  ASSERT_EQ(fixed.samples.size(), clean.samples.size());
  for (size_t k = 0; k < clean.samples.size(); ++k) {
    EXPECT_LT((fixed.samples[k].base_from_flange->translation -
               clean.samples[k].base_from_flange->translation)
                  .norm(),
              1e-9);
    EXPECT_EQ(fixed.samples[k].corners.size(), clean.samples[k].corners.size());
  }

  // calibrate refuses the spoiled set with the fix, accepts the fixed one.
  const testing::RunResult c =
      Run("calibrate --dataset=" + Path("spoiled.yaml") + " --out=" +
          Path("cal") + " --noloo");
  EXPECT_EQ(c.exit_code, 3) << c.err;
  EXPECT_THAT(c.err, HasSubstr("robot poses are flange_from_base"));
  const testing::RunResult f =
      Run("calibrate --dataset=" + Path("fixed/dataset.yaml") + " --out=" +
          Path("calfixed") + " --noloo");
  EXPECT_EQ(f.exit_code, 0) << f.err;
}

TEST_F(DiagnoseCliTest, Refusals) {
  EXPECT_EQ(Run("diagnose --out=" + Path("o")).exit_code, 2);
  EXPECT_EQ(Run("diagnose --dataset=" + Path("missing.yaml") + " --out=" +
                Path("o"))
                .exit_code,
            2);
}

}  // namespace
}  // namespace handeye
