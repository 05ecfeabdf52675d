// io/formats/camera_file.h: Kalibr camchains, ROS camera_info and OpenCV
// FileStorage calibrations written here by hand, read to the model and
// numbers they state; files that are none of them refused with the key.
#include "io/formats/camera_file.h"

#include <string>

#include <gtest/gtest.h>

#include "tests/io/io_test_util.h"

namespace handeye {
namespace {

using testing::TempDir;

constexpr char kCamchain[] = R"(cam0:
  camera_model: pinhole
  distortion_model: equidistant
  distortion_coeffs: [0.0123, -0.0045, 0.00067, -8.9e-05]
  intrinsics: [461.25, 460.5, 639.75, 511.25]
  resolution: [1280, 1024]
  rostopic: /cam0/image_raw
cam1:
  T_cn_cnm1:
  - [0.0, -1.0, 0.0, 0.1]
  - [1.0, 0.0, 0.0, 0.0]
  - [0.0, 0.0, 1.0, -0.02]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: omni
  distortion_model: radtan
  distortion_coeffs: [-0.15, 0.03, 0.0002, -0.0001]
  intrinsics: [1.2, 700.0, 701.0, 640.0, 512.0]
  resolution: [1280, 1024]
cam2:
  T_cn_cnm1:
  - [1.0, 0.0, 0.0, 0.1]
  - [0.0, 1.0, 0.0, 0.0]
  - [0.0, 0.0, 1.0, 0.0]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: ds
  distortion_model: none
  distortion_coeffs: []
  intrinsics: [-0.2, 0.6, 350.0, 351.0, 640.0, 512.0]
  resolution: [1280, 1024]
)";

TEST(CameraFile, KalibrCamchainThreeModelsAndTheirChain) {
  TempDir dir;
  CameraFile file;
  std::string error;
  ASSERT_TRUE(ReadCameraFile(dir.Write("camchain.yaml", kCamchain), &file,
                             &error))
      << error;
  EXPECT_EQ(file.kind, "Kalibr camchain");
  ASSERT_EQ(file.cameras.size(), 3u);
  const CameraModel& kb = file.cameras[0].model;
  EXPECT_EQ(kb.model, CameraModelType::kKannalaBrandt);
  EXPECT_EQ(kb.fx, 461.25);
  EXPECT_EQ(kb.fy, 460.5);
  EXPECT_EQ(kb.cx, 639.75);
  EXPECT_EQ(kb.cy, 511.25);
  EXPECT_EQ(kb.width, 1280);
  EXPECT_EQ(kb.height, 1024);
  EXPECT_EQ(kb.distortion,
            (std::vector<double>{0.0123, -0.0045, 0.00067, -8.9e-05}));
  EXPECT_FALSE(file.cameras[0].this_from_previous.has_value());
  const CameraModel& mei = file.cameras[1].model;
  EXPECT_EQ(mei.model, CameraModelType::kMei);
  EXPECT_EQ(mei.fx, 700.0);
  EXPECT_EQ(mei.distortion,
            (std::vector<double>{1.2, -0.15, 0.03, 0.0002, -0.0001}));
  ASSERT_TRUE(file.cameras[1].this_from_previous.has_value());
  const Rigid3d& t = *file.cameras[1].this_from_previous;
  EXPECT_NEAR((t.RotationMatrix() * Eigen::Vector3d::UnitX() -
               Eigen::Vector3d::UnitY())
                  .norm(),
              0.0, 1e-12);
  EXPECT_EQ(t.translation, Eigen::Vector3d(0.1, 0.0, -0.02));
  const CameraModel& ds = file.cameras[2].model;
  EXPECT_EQ(ds.model, CameraModelType::kDoubleSphere);
  EXPECT_EQ(ds.distortion, (std::vector<double>{-0.2, 0.6}));
  EXPECT_EQ(ds.fx, 350.0);
  EXPECT_EQ(ds.cx, 640.0);
}

TEST(CameraFile, RosCameraInfoModels) {
  TempDir dir;
  const std::string info = R"(image_width: 1280
image_height: 1024
camera_name: wrist
camera_matrix:
  rows: 3
  cols: 3
  data: [461.25, 0, 639.75, 0, 460.5, 511.25, 0, 0, 1]
distortion_model: equidistant
distortion_coefficients:
  rows: 1
  cols: 4
  data: [0.0123, -0.0045, 0.00067, -8.9e-05]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [461.25, 0, 639.75, 0, 0, 460.5, 511.25, 0, 0, 0, 1, 0]
)";
  CameraFile file;
  std::string error;
  ASSERT_TRUE(ReadCameraFile(dir.Write("info.yaml", info), &file, &error))
      << error;
  EXPECT_EQ(file.kind, "ROS camera_info");
  ASSERT_EQ(file.cameras.size(), 1u);
  const CameraModel& c = file.cameras[0].model;
  EXPECT_EQ(c.model, CameraModelType::kKannalaBrandt);
  EXPECT_EQ(c.fx, 461.25);
  EXPECT_EQ(c.fy, 460.5);
  EXPECT_EQ(c.cx, 639.75);
  EXPECT_EQ(c.cy, 511.25);
  EXPECT_EQ(c.width, 1280);
  EXPECT_EQ(c.distortion[3], -8.9e-05);

  std::string plumb = info;
  plumb.replace(plumb.find("equidistant"), 11, "plumb_bob");
  plumb.replace(plumb.find("cols: 4"), 7, "cols: 5");
  plumb.replace(plumb.find("-8.9e-05]"), 9, "-8.9e-05, 0.001]");
  ASSERT_TRUE(ReadCameraFile(dir.Write("plumb.yaml", plumb), &file, &error))
      << error;
  EXPECT_EQ(file.cameras[0].model.model, CameraModelType::kOpenCv);
  EXPECT_EQ(file.cameras[0].model.distortion.size(), 5u);

  std::string unknown = info;
  unknown.replace(unknown.find("equidistant"), 11, "fov");
  EXPECT_FALSE(ReadCameraFile(dir.Write("fov.yaml", unknown), &file, &error));
  EXPECT_NE(error.find("distortion_model"), std::string::npos) << error;
}

TEST(CameraFile, OpenCvFileStorage) {
  TempDir dir;
  const std::string storage = R"(%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1400.5, 0., 319.5, 0., 1399.25, 239.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.12, 0.05, 4.0e-04, -3.0e-04, 0. ]
avg_reprojection_error: 0.21
)";
  CameraFile file;
  std::string error;
  ASSERT_TRUE(ReadCameraFile(dir.Write("calib.yml", storage), &file, &error))
      << error;
  EXPECT_EQ(file.kind, "OpenCV FileStorage");
  const CameraModel& c = file.cameras[0].model;
  EXPECT_EQ(c.model, CameraModelType::kOpenCv);
  EXPECT_EQ(c.fx, 1400.5);
  EXPECT_EQ(c.fy, 1399.25);
  EXPECT_EQ(c.cy, 239.5);
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.distortion, (std::vector<double>{-0.12, 0.05, 4e-4, -3e-4, 0.0}));

  std::string skewed = storage;
  skewed.replace(skewed.find("1400.5, 0."), 10, "1400.5, 2.");
  EXPECT_FALSE(ReadCameraFile(dir.Write("skew.yml", skewed), &file, &error));
  EXPECT_NE(error.find("camera_matrix"), std::string::npos) << error;
}

TEST(CameraFile, RefusesWhatIsNotACameraFileAndCountMismatches) {
  TempDir dir;
  CameraFile file;
  std::string error;
  EXPECT_FALSE(
      ReadCameraFile(dir.Write("x.yaml", "format: handeye-dataset/1\n"),
                     &file, &error));
  EXPECT_NE(error.find("not a camera file"), std::string::npos) << error;
  // cam1 without its T_cn_cnm1.
  std::string chain = kCamchain;
  chain.erase(chain.find("  T_cn_cnm1:"), chain.find("  camera_model: omni") -
                                              chain.find("  T_cn_cnm1:"));
  EXPECT_FALSE(ReadCameraFile(dir.Write("c.yaml", chain), &file, &error));
  EXPECT_NE(error.find("cam1"), std::string::npos) << error;
  // Three cameras onto a one-camera dataset.
  ASSERT_TRUE(ReadCameraFile(dir.Write("ok.yaml", kCamchain), &file, &error));
  Dataset dataset;
  dataset.camera = CameraModel();
  EXPECT_FALSE(ApplyCameraFile(file, "ok.yaml", &dataset, &error));
  EXPECT_NE(error.find("3 cameras"), std::string::npos) << error;
  // A size that disagrees with the dataset's.
  file.cameras.resize(1);
  dataset.camera->width = 640;
  dataset.camera->height = 480;
  EXPECT_FALSE(ApplyCameraFile(file, "ok.yaml", &dataset, &error));
  EXPECT_NE(error.find("1280x1024"), std::string::npos) << error;
  dataset.camera->width = 1280;
  dataset.camera->height = 1024;
  ASSERT_TRUE(ApplyCameraFile(file, "ok.yaml", &dataset, &error)) << error;
  EXPECT_EQ(dataset.camera->model, CameraModelType::kKannalaBrandt);
}

}  // namespace
}  // namespace handeye
