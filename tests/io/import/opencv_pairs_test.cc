// io/import/import_opencv_pairs.cc and import_detections.cc: files written
// by cv::FileStorage in the test itself (the importer reads them through
// yaml-cpp, without OpenCV), read back against the matrices written.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "core/rotation.h"
#include "io/import/importers.h"
#include "tests/io/import/import_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using import_test::AnyNoteHas;
using import_test::RandomPoses;
using import_test::TempDir;
using import_test::WriteFile;
using testing::Rigid3Near;

constexpr double kClose = 1e-12;

cv::Mat ToMat(const Rigid3d& pose) {
  const Eigen::Matrix4d m = pose.Matrix();
  cv::Mat out;
  cv::eigen2cv(m, out);
  return out;
}

struct Pairs {
  std::vector<Rigid3d> hand, camera;
};

Pairs RandomPairs(int n) {
  return Pairs{RandomPoses(n), RandomPoses(n)};
}

bool Import(const std::string& kind, const std::string& path,
            const ImportOptions& options, Dataset* d, std::string* error) {
  std::vector<std::string> notes;
  return ImportDataset(kind, path, options, d, &notes, error);
}

TEST(ImportOpenCvPairsTest, IndexedKeysAsCamodocalWritesThem) {
  TempDir tmp;
  const Pairs pairs = RandomPairs(4);
  {
    cv::FileStorage fs(tmp.Sub("TransformPairsInput.yml"),
                       cv::FileStorage::WRITE);
    fs << "frameCount" << 4;
    for (int i = 0; i < 4; ++i) {
      fs << "T1_" + std::to_string(i) << ToMat(pairs.hand[i]);
      fs << "T2_" + std::to_string(i) << ToMat(pairs.camera[i]);
    }
  }
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportDataset("opencv_pairs", tmp.Sub("TransformPairsInput.yml"),
                            &d, &notes, &error))
      << error;
  ASSERT_EQ(d.samples.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(d.samples[i].id, std::to_string(i));
    EXPECT_THAT(*d.samples[i].base_from_flange,
                Rigid3Near(pairs.hand[i], kClose, kClose));
    EXPECT_THAT(*d.samples[i].camera_from_target,
                Rigid3Near(pairs.camera[i], kClose, kClose));
  }
  EXPECT_TRUE(AnyNoteHas(notes, "frameCount"));
  EXPECT_TRUE(AnyNoteHas(notes, "hand series 'T1'"));
}

// Lists of matrices under OpenCV's names, the other directions, and the
// camera series first in the file.
TEST(ImportOpenCvPairsTest, ListsOfMatricesAndDirections) {
  TempDir tmp;
  const Pairs pairs = RandomPairs(3);
  {
    std::vector<cv::Mat> hand, camera;
    for (int i = 0; i < 3; ++i) {
      hand.push_back(ToMat(pairs.hand[i].Inverse()));
      camera.push_back(ToMat(pairs.camera[i].Inverse()));
    }
    cv::FileStorage fs(tmp.Sub("pairs.yaml"), cv::FileStorage::WRITE);
    fs << "cam2target" << camera << "base2gripper" << hand;
  }
  ImportOptions options;
  options.opencv_hand = "base2gripper";
  options.opencv_camera = "cam2target";
  options.setup = Setup::kEyeToHand;
  Dataset d;
  std::string error;
  ASSERT_TRUE(Import("opencv_pairs", tmp.Sub("pairs.yaml"), options, &d,
                     &error))
      << error;
  ASSERT_EQ(d.samples.size(), 3u);
  EXPECT_EQ(d.setup, Setup::kEyeToHand);
  for (int i = 0; i < 3; ++i) {
    EXPECT_THAT(*d.samples[i].base_from_flange,
                Rigid3Near(pairs.hand[i], 1e-12, 1e-12));
    EXPECT_THAT(*d.samples[i].camera_from_target,
                Rigid3Near(pairs.camera[i], 1e-12, 1e-12));
  }
}

TEST(ImportOpenCvPairsTest, RefusalsNameTheFileAndLine) {
  TempDir tmp;
  const Pairs pairs = RandomPairs(2);
  {
    cv::FileStorage fs(tmp.Sub("p.yml"), cv::FileStorage::WRITE);
    fs << "T1_0" << ToMat(pairs.hand[0]) << "T2_0" << ToMat(pairs.camera[0]);
    fs << "T1_1" << ToMat(pairs.hand[1]);
  }
  Dataset d;
  std::string error;
  EXPECT_FALSE(Import("opencv_pairs", tmp.Sub("p.yml"), ImportOptions(), &d,
                      &error));
  EXPECT_THAT(error, HasSubstr("p.yml:"));
  EXPECT_THAT(error, HasSubstr("'T1_1' has no camera matrix of index 1"));

  {
    cv::Mat bad = ToMat(pairs.hand[0]);
    bad.at<double>(0, 0) = 3.0;
    cv::FileStorage fs(tmp.Sub("p.yml"), cv::FileStorage::WRITE);
    fs << "T1_0" << bad << "T2_0" << ToMat(pairs.camera[0]);
  }
  EXPECT_FALSE(Import("opencv_pairs", tmp.Sub("p.yml"), ImportOptions(), &d,
                      &error));
  EXPECT_THAT(error, HasSubstr("p.yml:4: 'T1_0'"));

  {
    cv::FileStorage fs(tmp.Sub("p.yml"), cv::FileStorage::WRITE);
    fs << "T1_0" << cv::Mat::eye(3, 3, CV_64F) << "T2_0"
       << ToMat(pairs.camera[0]);
  }
  EXPECT_FALSE(Import("opencv_pairs", tmp.Sub("p.yml"), ImportOptions(), &d,
                      &error));
  EXPECT_THAT(error, HasSubstr("got 3x3"));

  WriteFile(tmp.Sub("p.yml"), "%YAML:1.0\n---\nT1_0: [1, 2\n");
  EXPECT_FALSE(Import("opencv_pairs", tmp.Sub("p.yml"), ImportOptions(), &d,
                      &error));
  EXPECT_THAT(error, HasSubstr("p.yml:"));

  ImportOptions wrong;
  wrong.opencv_hand = "flange2base";
  EXPECT_FALSE(wrong.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("--hand"));
}

TEST(ImportDetectionsTest, FileStorageDetectionsWithDistortion) {
  TempDir tmp;
  const std::vector<Rigid3d> hands = RandomPoses(2);
  cv::Mat object(6, 3, CV_64F);
  for (int i = 0; i < 6; ++i) {
    object.at<double>(i, 0) = 0.02 * (i % 3);
    object.at<double>(i, 1) = 0.02 * (i / 3);
    object.at<double>(i, 2) = 0.0;
  }
  cv::Mat k = (cv::Mat_<double>(3, 3) << 800, 0, 320.5, 0, 805, 240.25, 0, 0,
               1);
  cv::Mat dist = (cv::Mat_<double>(1, 5) << -0.1, 0.02, 0.001, -0.002, 0.003);
  std::vector<cv::Mat> uv;
  {
    cv::FileStorage fs(tmp.Sub("detections.yml"), cv::FileStorage::WRITE);
    fs << "image_size" << cv::Size(640, 480);
    fs << "camera_matrix" << k << "distortion" << dist;
    fs << "object_points" << object;
    fs << "views" << "[";
    for (int v = 0; v < 2; ++v) {
      cv::Mat points(v == 0 ? 6 : 3, 2, CV_64F);
      for (int i = 0; i < points.rows; ++i) {
        points.at<double>(i, 0) = 100.0 + 10 * i + v;
        points.at<double>(i, 1) = 200.0 - 5 * i;
      }
      uv.push_back(points);
      const Eigen::Vector3d rvec = LogSO3(hands[v].RotationMatrix());
      cv::Mat r = (cv::Mat_<double>(3, 1) << rvec.x(), rvec.y(), rvec.z());
      cv::Mat t = (cv::Mat_<double>(3, 1) << hands[v].translation.x(),
                   hands[v].translation.y(), hands[v].translation.z());
      fs << "{" << "id" << "v" + std::to_string(v) << "image_points" << points;
      if (v == 1) fs << "ids" << std::vector<int>{5, 0, 2};
      fs << "gripper2base" << "{" << "rvec" << r << "tvec" << t << "}" << "}";
    }
    fs << "]";
  }
  Dataset d;
  std::string error;
  ASSERT_TRUE(Import("detections", tmp.Sub("detections.yml"), ImportOptions(),
                     &d, &error))
      << error;
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_EQ(d.camera->width, 640);
  EXPECT_EQ(d.camera->height, 480);
  EXPECT_EQ(d.camera->fx, 800);
  EXPECT_EQ(d.camera->fy, 805);
  EXPECT_EQ(d.camera->cx, 320.5);
  EXPECT_EQ(d.camera->cy, 240.25);
  EXPECT_EQ(d.camera->model, CameraModelType::kOpenCv);
  EXPECT_EQ(d.camera->distortion,
            (std::vector<double>{-0.1, 0.02, 0.001, -0.002, 0.003}));
  ASSERT_TRUE(d.target.has_value());
  EXPECT_EQ(d.target->type, TargetType::kPoints);
  ASSERT_EQ(d.target->points.size(), 6u);
  EXPECT_EQ(d.target->points[4], Eigen::Vector3d(0.02, 0.02, 0.0));
  ASSERT_EQ(d.samples.size(), 2u);
  EXPECT_EQ(d.samples[1].id, "v1");
  ASSERT_EQ(d.samples[0].corners.size(), 6u);
  ASSERT_EQ(d.samples[1].corners.size(), 3u);
  EXPECT_EQ(d.samples[1].corners[0].id, 5);
  EXPECT_EQ(d.samples[1].corners[2].uv,
            Eigen::Vector2d(uv[1].at<double>(2, 0), uv[1].at<double>(2, 1)));
  for (int v = 0; v < 2; ++v) {
    EXPECT_THAT(*d.samples[v].base_from_flange,
                Rigid3Near(hands[v], 1e-12, 1e-12));
  }
  // And it writes a dataset that validates.
  std::vector<std::string> notes;
  ASSERT_TRUE(ImportAndWrite("detections", tmp.Sub("detections.yml"),
                             tmp.Sub("out"), &notes, &error))
      << error;
}

TEST(ImportDetectionsTest, RefusalsNameTheFileAndLine) {
  TempDir tmp;
  const std::string head =
      "image_size: [640, 480]\n"
      "camera_matrix: [[800, 0, 320], [0, 800, 240], [0, 0, 1]]\n"
      "object_points: [[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0], [0.1, 0.1, 0]]\n"
      "views:\n";
  WriteFile(tmp.Sub("d.yaml"),
            head + "  - image_points: [[1, 2], [3, 4]]\n"
                   "    base_from_flange: {rvec: [0, 0, 0], tvec: [0, 0, 1]}\n");
  Dataset d;
  std::string error;
  EXPECT_FALSE(
      Import("detections", tmp.Sub("d.yaml"), ImportOptions(), &d, &error));
  EXPECT_THAT(error, HasSubstr("d.yaml:5"));
  EXPECT_THAT(error, HasSubstr("give 'ids'"));

  WriteFile(tmp.Sub("d.yaml"),
            head + "  - image_points: [[1, 2], [3, 4], [5, 6], [7, 8]]\n");
  EXPECT_FALSE(
      Import("detections", tmp.Sub("d.yaml"), ImportOptions(), &d, &error));
  EXPECT_THAT(error, HasSubstr("d.yaml:5"));
  EXPECT_THAT(error, HasSubstr("no hand pose"));

  // A corner far outside the image: refused by the dataset's validation,
  // naming the input file, never the output that is not written.
  WriteFile(tmp.Sub("d.yaml"),
            head + "  - image_points: [[1, 2], [3, 4], [5, 6], [7000, 8]]\n"
                   "    base_from_flange: {rvec: [0, 0, 0], tvec: [0, 0, 1]}\n");
  std::vector<std::string> notes;
  EXPECT_FALSE(ImportAndWrite("detections", tmp.Sub("d.yaml"), tmp.Sub("out"),
                              &notes, &error));
  EXPECT_THAT(error, HasSubstr("d.yaml"));
  EXPECT_THAT(error, Not(HasSubstr("dataset.yaml")));
  EXPECT_THAT(error, HasSubstr("nothing written"));
  EXPECT_FALSE(std::filesystem::exists(tmp.Sub("out/dataset.yaml")));
}

// A detections file without an image size (or intrinsics) takes the
// camera flags: --camera_width / --camera_height alone set the size and
// keep the file's camera matrix; --intrinsics replaces the matrix.
TEST(ImportDetectionsTest, CameraFlagsSupplyWhatTheFileLacks) {
  TempDir tmp;
  const std::string points =
      "object_points: [[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0], [0.1, 0.1, 0]]\n"
      "views:\n"
      "  - image_points: [[100, 200], [300, 200], [100, 400], [300, 400]]\n"
      "    base_from_flange: {rvec: [0, 0, 0], tvec: [0, 0, 1]}\n";
  WriteFile(tmp.Sub("d.yaml"),
            "camera_matrix: [[800, 0, 320], [0, 805, 240], [0, 0, 1]]\n" +
                points);
  Dataset d;
  std::string error;
  // Neither the file nor the flags: refused, naming the flags.
  EXPECT_FALSE(
      Import("detections", tmp.Sub("d.yaml"), ImportOptions(), &d, &error));
  EXPECT_THAT(error, HasSubstr("missing image size"));
  EXPECT_THAT(error, HasSubstr("--camera_width"));

  ImportOptions size_only;
  size_only.camera = CameraModel{};
  size_only.camera->width = 1280;
  size_only.camera->height = 960;
  ASSERT_TRUE(
      Import("detections", tmp.Sub("d.yaml"), size_only, &d, &error))
      << error;
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_EQ(d.camera->width, 1280);
  EXPECT_EQ(d.camera->height, 960);
  EXPECT_EQ(d.camera->fx, 800);
  EXPECT_EQ(d.camera->fy, 805);

  // No camera matrix in the file: --intrinsics with a size gives both.
  WriteFile(tmp.Sub("e.yaml"), points);
  ImportOptions given;
  given.camera = CameraModel{};
  given.camera->fx = 610;
  given.camera->fy = 612;
  given.camera->cx = 330;
  given.camera->cy = 250;
  given.camera->width = 640;
  given.camera->height = 480;
  ASSERT_TRUE(Import("detections", tmp.Sub("e.yaml"), given, &d, &error))
      << error;
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_EQ(d.camera->width, 640);
  EXPECT_EQ(d.camera->height, 480);
  EXPECT_EQ(d.camera->fx, 610);
  EXPECT_EQ(d.camera->cy, 250);
}

}  // namespace
}  // namespace handeye
