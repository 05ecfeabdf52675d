// `handeye calibrate` and the symmetric-board relabelling guard
// (tools/calib/pipeline.h UnifyTargetLabels): turned views of a consistent
// dataset are relabelled; a wrong robot model is not "explained" by turning
// half of the views but refused (exit 2) with the likelier cause.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "io/formats/dataset_io.h"
#include "tests/tools/cli/cli_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;

class RelabelGuardTest : public testing::CliTest {
 protected:
  RelabelGuardTest() : CliTest("relabel_guard") {}

  // A simulated 20-view eye-in-hand chessboard dataset (seed 1).
  Dataset Simulated() {
    const testing::RunResult sim =
        Run("simulate --views=20 --seed=1 --out=" + Path("sim"));
    EXPECT_EQ(sim.exit_code, 0) << sim.err;
    Dataset dataset;
    std::string error;
    EXPECT_TRUE(ReadDataset(Path("sim/dataset.yaml"), &dataset, nullptr,
                            &error))
        << error;
    return dataset;
  }
  void Write(const Dataset& dataset) {
    std::string error;
    ASSERT_TRUE(WriteDataset(dataset, Path("d.yaml"), &error)) << error;
  }
};

TEST_F(RelabelGuardTest, HalfTurnedViewsAreRelabelled) {
  Dataset dataset = Simulated();
  ASSERT_EQ(dataset.samples.size(), 20u);
  const int n = NumCorners(*dataset.target);
  ASSERT_NE(dataset.target->cols, dataset.target->rows);
  // A half turn of a rectangular grid maps corner k to n - 1 - k.
  for (int i : {3, 8, 15}) {
    for (CornerObservation& c : dataset.samples[i].corners) c.id = n - 1 - c.id;
    std::sort(dataset.samples[i].corners.begin(),
              dataset.samples[i].corners.end(),
              [](const CornerObservation& x, const CornerObservation& y) {
                return x.id < y.id;
              });
  }
  Write(dataset);
  const testing::RunResult r =
      Run("calibrate --noloo --dataset=" + Path("d.yaml") + " --out=" +
          Path("out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("3 views saw the symmetric board turned"));
  EXPECT_THAT(r.out, HasSubstr("\"004\" (180 deg) \"009\" (180 deg) \"016\" "
                               "(180 deg)"));
  EXPECT_THAT(r.out, HasSubstr("QA PASS"));
}

TEST_F(RelabelGuardTest, AWrongDhKeyIsRefusedNotRelabelled) {
  Dataset dataset = Simulated();
  ASSERT_TRUE(dataset.robot.has_value());
  // Joint 2's twist (-90 deg) taken as 0, as if the key had been left out.
  ASSERT_NEAR(dataset.robot->joints[1].alpha, -M_PI / 2, 1e-12);
  dataset.robot->joints[1].alpha = 0.0;
  Write(dataset);
  const testing::RunResult r =
      Run("calibrate --noloo --dataset=" + Path("d.yaml") + " --out=" +
          Path("out"));
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.err, HasSubstr("of 20 views disagree with the robot motion"));
  EXPECT_THAT(r.err, HasSubstr("the robot model (DH parameters"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(Path("out/result.yaml")));
  EXPECT_FALSE(std::filesystem::exists(Path("out/report.html")));
}

}  // namespace
}  // namespace handeye
