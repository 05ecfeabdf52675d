// dataset.yaml's camera rig: `cameras:` and per-sample `views:` read,
// refused with the names at fault, and written back.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/rig.h"
#include "io/formats/dataset_io.h"
#include "io/formats/result_io.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;

constexpr char kRigHeader[] = R"(format: handeye-dataset/1
setup: eye_in_hand
cameras:
  - {id: left, width: 640, height: 480, model: pinhole, intrinsics: [500, 501, 320, 240]}
  - {id: right, width: 800, height: 600, model: opencv, intrinsics: [600, 602, 400, 300], distortion: [0.1, -0.05, 0, 0]}
target: {type: chessboard, cols: 9, rows: 6, square: 0.025}
samples:
)";

std::string SampleText(const std::string& id, const std::string& views) {
  return "  - id: \"" + id +
         "\"\n    base_from_flange: {t: [0.1, 0.2, 0.3], q_wxyz: [1, 0, 0, "
         "0]}\n    views:\n" +
         views;
}

constexpr char kBothViews[] =
    "      - {camera: left, corners: [[0, 100.5, 200.25], [53, 300, 400]]}\n"
    "      - {camera: right, camera_from_target: {t: [0, 0, 0.5], q_wxyz: "
    "[1, 0, 0, 0]}}\n";

std::string GoodRig() {
  return std::string(kRigHeader) + SampleText("001", kBothViews) +
         SampleText("002", kBothViews) + SampleText("003", kBothViews);
}

bool Parse(const std::string& text, Dataset* dataset, std::string* error) {
  std::vector<std::string> warnings;
  return ParseDataset(text, "rig.yaml", dataset, &warnings, error);
}

TEST(DatasetRigTest, ReadsCamerasAndViews) {
  Dataset d;
  std::string error;
  ASSERT_TRUE(Parse(GoodRig(), &d, &error)) << error;
  ASSERT_TRUE(IsRig(d));
  EXPECT_FALSE(d.camera.has_value());
  ASSERT_EQ(d.cameras.size(), 2u);
  EXPECT_EQ(d.cameras[0].id, "left");
  EXPECT_EQ(d.cameras[1].id, "right");
  EXPECT_DOUBLE_EQ(d.cameras[0].model.fy, 501.0);
  EXPECT_EQ(d.cameras[1].model.width, 800);
  EXPECT_EQ(d.cameras[1].model.distortion.size(), 4u);
  ASSERT_EQ(d.samples.size(), 3u);
  const Sample& s = d.samples[1];
  EXPECT_TRUE(s.corners.empty());
  ASSERT_EQ(s.views.size(), 2u);
  EXPECT_EQ(s.views[0].camera, "left");
  ASSERT_EQ(s.views[0].corners.size(), 2u);
  EXPECT_EQ(s.views[0].corners[1].id, 53);
  EXPECT_DOUBLE_EQ(s.views[0].corners[0].uv.y(), 200.25);
  ASSERT_TRUE(s.views[1].camera_from_target.has_value());
  EXPECT_DOUBLE_EQ(s.views[1].camera_from_target->translation.z(), 0.5);
  EXPECT_TRUE(ValidateRig(d, &error)) << error;
}

TEST(DatasetRigTest, WritesAndReadsBack) {
  Dataset d;
  std::string error;
  ASSERT_TRUE(Parse(GoodRig(), &d, &error)) << error;
  GroundTruth truth;
  truth.cameras = {{"left", Rigid3d::FromRotationTranslation(
                                Eigen::Matrix3d::Identity(),
                                Eigen::Vector3d(0.05, 0, 0.1))},
                   {"right", Rigid3d::FromRotationTranslation(
                                 Eigen::Matrix3d::Identity(),
                                 Eigen::Vector3d(-0.05, 0, 0.1))}};
  truth.world_side = Rigid3d::FromRotationTranslation(
      Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.6, 0, 0));
  truth.robot_side = truth.cameras[0].second;
  d.ground_truth = truth;
  const std::string text = DatasetToYaml(d);
  EXPECT_THAT(text, HasSubstr("flange_from_right"));
  EXPECT_THAT(text, HasSubstr("base_from_target"));
  Dataset back;
  ASSERT_TRUE(Parse(text, &back, &error)) << error << "\n" << text;
  ASSERT_EQ(back.cameras.size(), 2u);
  EXPECT_EQ(back.cameras[1].id, "right");
  EXPECT_DOUBLE_EQ(back.cameras[1].model.cx, 400.0);
  ASSERT_EQ(back.samples.size(), 3u);
  ASSERT_EQ(back.samples[2].views.size(), 2u);
  EXPECT_EQ(back.samples[2].views[0].corners.size(), 2u);
  EXPECT_TRUE(back.samples[2].views[1].camera_from_target.has_value());
  ASSERT_TRUE(back.ground_truth.has_value());
  ASSERT_EQ(back.ground_truth->cameras.size(), 2u);
  EXPECT_EQ(back.ground_truth->cameras[1].first, "right");
  EXPECT_DOUBLE_EQ(back.ground_truth->cameras[1].second.translation.x(),
                   -0.05);
  EXPECT_DOUBLE_EQ(back.ground_truth->world_side.translation.x(), 0.6);
}

TEST(DatasetRigTest, RefusesAViewOfAnUnknownCamera) {
  const std::string text =
      std::string(kRigHeader) + SampleText("001", kBothViews) +
      SampleText("002", kBothViews) +
      SampleText("003", "      - {camera: middle, corners: [[0, 1, 2]]}\n");
  Dataset d;
  std::string error;
  EXPECT_FALSE(Parse(text, &d, &error));
  EXPECT_THAT(error, HasSubstr("\"003\""));
  EXPECT_THAT(error, HasSubstr("unknown camera 'middle'"));
}

TEST(DatasetRigTest, RefusesTwoViewsOfOneCameraInASample) {
  const std::string text =
      std::string(kRigHeader) + SampleText("001", kBothViews) +
      SampleText("002", std::string(kBothViews) +
                        "      - {camera: left, corners: [[1, 3, 4]]}\n") +
      SampleText("003", kBothViews);
  Dataset d;
  std::string error;
  EXPECT_FALSE(Parse(text, &d, &error));
  EXPECT_THAT(error, HasSubstr("\"002\""));
  EXPECT_THAT(error, HasSubstr("two views of camera 'left'"));
}

TEST(DatasetRigTest, RefusesACameraSeenInFewerThanThreeSamples) {
  const std::string left_only =
      "      - {camera: left, corners: [[0, 100, 200]]}\n";
  const std::string text = std::string(kRigHeader) +
                           SampleText("001", kBothViews) +
                           SampleText("002", kBothViews) +
                           SampleText("003", left_only);
  Dataset d;
  std::string error;
  EXPECT_FALSE(Parse(text, &d, &error));
  EXPECT_THAT(error, HasSubstr("camera 'right' sees the target in 2 samples"));
  EXPECT_THAT(error, HasSubstr("\"001\", \"002\""));
}

TEST(DatasetRigTest, RefusesMixingTheSingleCameraAndTheRigForms) {
  Dataset d;
  std::string error;
  const std::string both = "camera: {width: 640, height: 480, intrinsics: "
                           "[500, 500, 320, 240]}\ncameras:";
  std::string text = GoodRig();
  text.replace(text.find("cameras:"), 8, both);
  EXPECT_FALSE(Parse(text, &d, &error));
  EXPECT_THAT(error, HasSubstr("either 'camera'"));

  text = GoodRig();
  const std::string flat = "    corners: [[0, 1, 2]]\n    views:\n";
  text.replace(text.find("    views:\n"), 11, flat);
  EXPECT_FALSE(Parse(text, &d, &error));
  EXPECT_THAT(error, HasSubstr("'views'"));
}

TEST(DatasetRigTest, ValidateRigNamesTheCameraAndSample) {
  Dataset d;
  std::string error;
  ASSERT_TRUE(Parse(GoodRig(), &d, &error)) << error;
  Dataset bad = d;
  bad.samples[0].views[1].camera = "middle";
  EXPECT_FALSE(ValidateRig(bad, &error));
  EXPECT_THAT(error, HasSubstr("\"001\""));
  EXPECT_THAT(error, HasSubstr("'middle'"));
  bad = d;
  bad.samples[2].views[1].camera = "left";
  EXPECT_FALSE(ValidateRig(bad, &error));
  EXPECT_THAT(error, HasSubstr("two views of camera 'left'"));
  bad = d;
  bad.samples[2].views.pop_back();
  EXPECT_FALSE(ValidateRig(bad, &error));
  EXPECT_THAT(error, HasSubstr("camera 'right' sees the target in 2"));
}

TEST(DatasetRigTest, RigCameraDatasetIsTheSingleCameraView) {
  Dataset d;
  std::string error;
  ASSERT_TRUE(Parse(GoodRig(), &d, &error)) << error;
  const Dataset left = RigCameraDataset(d, 0);
  ASSERT_TRUE(left.camera.has_value());
  EXPECT_DOUBLE_EQ(left.camera->fy, 501.0);
  ASSERT_EQ(left.samples.size(), 3u);
  EXPECT_EQ(left.samples[0].corners.size(), 2u);
  EXPECT_TRUE(left.samples[0].views.empty());
  const Dataset right = RigCameraDataset(d, 1);
  ASSERT_EQ(right.samples.size(), 3u);
  EXPECT_TRUE(right.samples[1].corners.empty());
  EXPECT_TRUE(right.samples[1].camera_from_target.has_value());
  EXPECT_EQ(RigCameraUnknownName(Setup::kEyeToHand, "right"),
            "base_from_right");
  EXPECT_STREQ(RigSharedUnknownName(Setup::kEyeToHand), "flange_from_target");
}

// result.yaml of a rig: the unknowns and derived transforms under their
// names, read back into RigSolution (the first camera and the shared one
// also as robot_side / world_side).
TEST(DatasetRigTest, RigResultWritesAndReadsBack) {
  for (handeye::Setup setup : {Setup::kEyeInHand, Setup::kEyeToHand}) {
    const auto pose = [](double x) {
      return Rigid3d::FromRotationTranslation(
          Eigen::AngleAxisd(x, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
          Eigen::Vector3d(x, 0.0, 0.0));
    };
    CalibrationResult r;
    r.setup = setup;
    r.closed_form.method = "dq_two_step";
    RigSolution rig;
    rig.closed_form = {{RigCameraUnknownName(setup, "left"), pose(0.1)},
                       {RigCameraUnknownName(setup, "right"), pose(0.2)},
                       {RigSharedUnknownName(setup), pose(0.3)}};
    rig.refined = {{RigCameraUnknownName(setup, "left"), pose(0.4)},
                   {RigCameraUnknownName(setup, "right"), pose(0.5)},
                   {RigSharedUnknownName(setup), pose(0.6)}};
    rig.derived = {{"left_from_right", pose(0.7)}};
    r.rig = rig;
    r.exports = TransformExports(rig.derived);
    const std::string text = ResultToYaml(r);
    EXPECT_THAT(text, HasSubstr("derived:"));
    EXPECT_EQ(r.exports.count(
                  "ros_static_transform_publisher.left_from_right"),
              1u);
    EXPECT_THAT(r.exports["ros_static_transform_publisher.left_from_right"],
                HasSubstr(" left right"));
    CalibrationResult back;
    std::vector<std::string> warnings;
    std::string error;
    ASSERT_TRUE(ParseResult(text, "result.yaml", &back, &warnings, &error))
        << error << "\n" << text;
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    ASSERT_TRUE(back.rig.has_value());
    ASSERT_EQ(back.rig->refined.size(), 3u);
    EXPECT_EQ(back.rig->refined[1].name, RigCameraUnknownName(setup, "right"));
    EXPECT_NEAR(back.rig->refined[1].pose.translation.x(), 0.5, 1e-12);
    ASSERT_EQ(back.rig->derived.size(), 1u);
    EXPECT_NEAR(back.rig->derived[0].pose.translation.x(), 0.7, 1e-12);
    const bool eih = setup == Setup::kEyeInHand;
    ASSERT_TRUE(back.refined.has_value());
    EXPECT_NEAR(back.refined->robot_side.translation.x(), eih ? 0.4 : 0.6,
                1e-12);
    EXPECT_NEAR(back.refined->world_side.translation.x(), eih ? 0.6 : 0.4,
                1e-12);
    EXPECT_NEAR(back.closed_form.world_side.translation.x(), eih ? 0.3 : 0.1,
                1e-12);
  }
}

}  // namespace
}  // namespace handeye
