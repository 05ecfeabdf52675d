// io/formats/dataset_io.h, the file as a whole: a valid dataset, write/read
// round trips, JSON, image paths, the file-level refusals, the ground truth's
// names, unknown and duplicate keys. Poses, samples and the models have their
// own files (dataset_poses_test.cc, dataset_samples_test.cc,
// dataset_models_test.cc).
#include "io/formats/dataset_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tests/io/formats/dataset_io_test_util.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::StartsWith;
using namespace dataset_test;  // NOLINT: the fixture

// ------------------------------------------------------------ valid input

TEST_F(DatasetIoTest, ReadsAValidDataset) {
  ASSERT_TRUE(Read(std::string(kHeader) + kGoodSample)) << error_;
  EXPECT_THAT(warnings_, IsEmpty());
  EXPECT_EQ(dataset_.setup, Setup::kEyeInHand);
  ASSERT_TRUE(dataset_.camera.has_value());
  EXPECT_EQ(dataset_.camera->model, CameraModelType::kOpenCv);
  EXPECT_EQ(dataset_.camera->distortion.size(), 5u);
  ASSERT_TRUE(dataset_.target.has_value());
  EXPECT_EQ(NumCorners(*dataset_.target), 54);
  ASSERT_TRUE(dataset_.robot.has_value());
  EXPECT_EQ(dataset_.robot->name, "paper");
  ASSERT_EQ(dataset_.samples.size(), 1u);
  const Sample& s = dataset_.samples[0];
  EXPECT_EQ(s.id, "001");
  ASSERT_TRUE(s.joints.has_value());
  EXPECT_EQ(s.joints->size(), 6u);
  ASSERT_EQ(s.corners.size(), 2u);
  EXPECT_EQ(s.corners[1].id, 53);
  EXPECT_EQ(s.corners[0].uv, Eigen::Vector2d(100.5, 200.25));
  Rigid3d base_from_flange;
  EXPECT_TRUE(SampleBaseFromFlange(dataset_, s, &base_from_flange));
}


TEST_F(DatasetIoTest, WriteReadRoundTrip) {
  for (handeye::Setup setup : {Setup::kEyeInHand, Setup::kEyeToHand}) {
    SCOPED_TRACE(SetupName(setup));
    const Dataset original = RandomDataset(setup);
    for (const Sample& s : original.samples) {
      if (!s.image.empty()) dir_.Write(s.image, "");
    }
    const std::string path = dir_.File("dataset.yaml");
    std::string error;
    ASSERT_TRUE(WriteDataset(original, path, &error)) << error;
    const std::string text = testing::ReadFileText(path);
    EXPECT_THAT(text, StartsWith("format: handeye-dataset/1\n"));
    EXPECT_THAT(text, HasSubstr("units: {length: m, angle: rad}\n"));
    Dataset again;
    std::vector<std::string> warnings;
    ASSERT_TRUE(ReadDataset(path, &again, &warnings, &error)) << error;
    EXPECT_THAT(warnings, IsEmpty());
    ExpectDatasetNear(again, original, kTol);
    // Numbers are written to read back exactly.
    EXPECT_EQ(again.camera->cx, original.camera->cx);
    EXPECT_EQ(again.samples[3].corners[2].uv,
              original.samples[3].corners[2].uv);
    EXPECT_EQ((*again.samples[1].joints)[4], (*original.samples[1].joints)[4]);
    EXPECT_EQ(DatasetToYaml(again), text);
  }
}

TEST_F(DatasetIoTest, JsonIsAccepted) {
  const std::string json = R"({
  "format": "handeye-dataset/1",
  "setup": "eye_in_hand",
  "units": {"length": "mm", "angle": "deg"},
  "robot": {"model": "paper"},
  "samples": [
    {"id": "001", "joints": [0, 10, 20, 30, 40, 50],
     "camera_from_target": {"t": [0, 0, 500], "rotvec": [0, 0, 90]}},
    {"id": "002", "base_from_flange": {"t": [100, 0, 0], "q_wxyz": [1, 0, 0, 0]},
     "camera_from_target": {"t": [0, 0, 500], "q_xyzw": [0, 0, 0, 1]}}
  ]
})";
  ASSERT_TRUE(Read(json)) << error_;
  EXPECT_THAT(warnings_, IsEmpty());
  ASSERT_EQ(dataset_.samples.size(), 2u);
  EXPECT_NEAR((*dataset_.samples[0].joints)[5], 50 * kDeg, kTol);
  EXPECT_NEAR(RotationAngle(dataset_.samples[0].camera_from_target->rotation),
              M_PI / 2,
              kTol);
  EXPECT_NEAR(dataset_.samples[1].base_from_flange->translation.x(), 0.1, kTol);
}


TEST_F(DatasetIoTest, ImagePathsAreRelativeToTheDatasetFile) {
  dir_.Write("images/001.png", "not really a png");
  ASSERT_TRUE(Read(std::string(kHeader) +
                   "  - id: \"001\"\n    image: images/001.png\n"
                   "    joints: [0, 0, 0, 0, 0, 0]\n"))
      << error_;
  EXPECT_THAT(warnings_, IsEmpty());
  EXPECT_EQ(dataset_.samples[0].image, "images/001.png");
  EXPECT_EQ(ResolveDatasetPath(path_, "images/001.png"),
            dir_.File("images/001.png"));
  EXPECT_EQ(ResolveDatasetPath(path_, "/abs/x.png"), "/abs/x.png");
  EXPECT_EQ(ResolveDatasetPath("dataset.yaml", "a/b.png"), "a/b.png");
}

// ----------------------------------------------- refusals, one per message

TEST_F(DatasetIoTest, MissingFile) {
  const std::string path = dir_.File("nope.yaml");
  EXPECT_FALSE(ReadDataset(path, &dataset_, &warnings_, &error_));
  EXPECT_EQ(error_, path + ": cannot read: No such file or directory");
}

TEST_F(DatasetIoTest, DirectoryInsteadOfFile) {
  EXPECT_FALSE(ReadDataset(dir_.path(), &dataset_, &warnings_, &error_));
  EXPECT_EQ(error_, dir_.path() + ": cannot read: is a directory");
}

TEST_F(DatasetIoTest, EmptyFile) {
  EXPECT_FALSE(Read(""));
  EXPECT_EQ(error_, path_ + ": the file is empty");
}

TEST_F(DatasetIoTest, YamlSyntaxErrorNamesTheLine) {
  EXPECT_FALSE(
      Read("format: handeye-dataset/1\nsetup: eye_in_hand\n"
           "samples:\n  - id: \"001\"\n    joints: [1, 2\n"));
  EXPECT_THAT(error_, StartsWith(path_ + ":6: YAML syntax error: "));
  EXPECT_FALSE(
      Read("format: handeye-dataset/1\nsetup: eye_in_hand\n"
           "  samples: 3\n"));
  EXPECT_THAT(error_, StartsWith(path_ + ":3: YAML syntax error: "));
}

TEST_F(DatasetIoTest, TabIndentationIsNamed) {
  EXPECT_FALSE(
      Read("format: handeye-dataset/1\nsetup: eye_in_hand\nsamples:\n"
           "  - id: \"1\"\n\tjoints: [1]\n"));
  EXPECT_EQ(error_,
            path_ +
                ":5: YAML syntax error: end of map not found (line 5 "
                "is indented with a tab; YAML allows spaces only)");
}

TEST_F(DatasetIoTest, NotAMapping) {
  ExpectError("- a\n- b\n",
              "- a",
              "not a handeye dataset: expected a mapping with 'format: "
              "handeye-dataset/1' at the top level");
}

TEST_F(DatasetIoTest, FormatMissing) {
  ExpectError("setup: eye_in_hand\nsamples: []\n",
              "setup",
              "key 'format': missing (expected 'format: handeye-dataset/1')");
}

TEST_F(DatasetIoTest, FormatWrong) {
  ExpectError(Replace(std::string(kHeader) + kGoodSample,
                      "handeye-dataset/1",
                      "handeye-result/1"),
              "format:",
              "key 'format': expected 'handeye-dataset/1', got "
              "'handeye-result/1'");
}

TEST_F(DatasetIoTest, UnknownSetup) {
  ExpectError(
      Replace(std::string(kHeader) + kGoodSample, "eye_in_hand", "eye_on_hand"),
      "setup:",
      "key 'setup': unknown setup 'eye_on_hand' (eye_in_hand: camera "
      "on the flange, or eye_to_hand: camera fixed)");
}

TEST_F(DatasetIoTest, UnknownUnits) {
  ExpectError(Replace(std::string(kHeader) + kGoodSample,
                      "setup: eye_in_hand\n",
                      "setup: eye_in_hand\nunits: {length: cm}\n"),
              "units:",
              "key 'units.length': unknown length unit 'cm' (m or mm)");
  ExpectError(Replace(std::string(kHeader) + kGoodSample,
                      "setup: eye_in_hand\n",
                      "setup: eye_in_hand\nunits: {angle: grad}\n"),
              "units:",
              "key 'units.angle': unknown angle unit 'grad' (rad or deg)");
}

TEST_F(DatasetIoTest, NoSamples) {
  ExpectError("format: handeye-dataset/1\nsetup: eye_in_hand\n",
              "format",
              "key 'samples': missing (the list of views)");
  ExpectError("format: handeye-dataset/1\nsetup: eye_in_hand\nsamples: []\n",
              "samples",
              "key 'samples': expected a non-empty list of samples (- id: "
              "\"001\" ...)");
}


TEST_F(DatasetIoTest, GroundTruthUsesTheSetupsNames) {
  const std::string base = std::string(kHeader) + kGoodSample;
  ASSERT_TRUE(
      Read(base +
           "ground_truth:\n"
           "  flange_from_camera: {t: [0, 0, 0.1], q_wxyz: [1, 0, 0, 0]}\n"
           "  base_from_target: {t: [1, 0, 0], q_wxyz: [1, 0, 0, 0]}\n"
           "  pixel_noise: 0.5\n"))
      << error_;
  ASSERT_TRUE(dataset_.ground_truth.has_value());
  EXPECT_EQ(dataset_.ground_truth->robot_side.translation.z(), 0.1);
  EXPECT_EQ(dataset_.ground_truth->world_side.translation.x(), 1.0);
  EXPECT_EQ(dataset_.ground_truth->pixel_noise, 0.5);
  ExpectError(
      Replace(base, "eye_in_hand", "eye_to_hand") +
          "ground_truth:\n"
          "  flange_from_camera: {t: [0, 0, 0.1], q_wxyz: [1, 0, 0, 0]}\n",
      "flange_from_camera:",
      "key 'ground_truth.flange_from_camera': is the eye_in_hand name "
      "of an unknown; for setup eye_to_hand give 'flange_from_target' "
      "and 'base_from_camera'");
  ExpectError(
      base +
          "ground_truth:\n"
          "  flange_from_camera: {t: [0, 0, 0.1], q_wxyz: [1, 0, 0, 0]}\n",
      "flange_from_camera:",
      "key 'ground_truth.base_from_target': missing");
}

TEST_F(DatasetIoTest, UnknownKeysAreWarnings) {
  std::string text =
      std::string(kHeader) + kGoodSample +
      "  - id: \"002\"\n    imgae: a.png\n"
      "    base_from_flange: {t: [0, 0, 0], q_wxyz: [1, 0, 0, 0], frame: "
      "tool0}\n"
      "    camera_from_target: {t: [0, 0, 1], q_wxyz: [1, 0, 0, 0]}\n"
      "comment: recorded on Monday\n";
  text = Replace(text, "  model: opencv\n", "  model: opencv\n  focal: 8\n");
  ASSERT_TRUE(Read(text)) << error_;
  EXPECT_THAT(
      warnings_,
      ElementsAre(At("comment:") + "unknown key 'comment' (ignored)",
                  At("focal:") + "unknown key 'camera.focal' (ignored)",
                  At("imgae:") +
                      "sample \"002\": unknown key 'imgae' (ignored; "
                      "did you mean 'image'?)",
                  At("frame: tool0") + "sample \"002\": unknown key "
                                       "'base_from_flange.frame' (ignored)"));
}

TEST_F(DatasetIoTest, DuplicateKey) {
  const std::string text = Replace(std::string(kHeader) + kGoodSample,
                                   "  height: 480\n",
                                   "  height: 480\n  width: 641\n");
  EXPECT_FALSE(Read(text));
  EXPECT_EQ(error_,
            At("width: 641") +
                "key 'camera.width': given twice (first at line " +
                std::to_string(LineOf(text, "width: 640")) + ")");
}


}  // namespace
}  // namespace handeye
