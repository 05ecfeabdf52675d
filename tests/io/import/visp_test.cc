// `--from=visp` on ViSP data folders written here from known poses: rMe
// taken as is, the camera XML, the target descriptions, file:line errors.
#include "io/import/importers.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/io/import/import_test_util.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using testing::Rigid3Near;
using namespace import_test;  // NOLINT: the fixture helpers

// ---- ViSP -------------------------------------------------------------------

const char kVispCameraXml[] = R"(<?xml version="1.0"?>
<root>
  <!--This file stores intrinsic camera parameters-->
  <camera>
    <name>Camera</name>
    <image_width>8</image_width>
    <image_height>6</image_height>
    <model>
      <type>perspectiveProjWithoutDistortion</type>
      <px>600</px>
      <py>601</py>
      <u0>320</u0>
      <v0>240</v0>
    </model>
    <model>
      <!--Projection model type-->
      <type>perspectiveProjWithDistortion</type>
      <px>605.5</px>
      <py>606.25</py>
      <u0>321.5</u0>
      <v0>241.75</v0>
      <kud>-0.125</kud>
      <kdu>0.13</kdu>
    </model>
  </camera>
</root>
)";

void WriteVispFolder(const std::string& dir,
                     const std::vector<Rigid3d>& poses,
                     const std::string& prefix) {
  for (size_t i = 0; i < poses.size(); ++i) {
    const std::string n = std::to_string(i + 1);
    WriteFile(dir + "/" + prefix + "pose_rPe_" + n + ".yaml",
              VispPoseYaml(poses[i]));
    WritePng(dir + "/" + prefix + "image-" + n + ".png", 8, 6);
  }
  WriteFile(dir + "/" + prefix + "camera.xml", kVispCameraXml);
}

TEST(ImportVispTest, ChessboardEyeInHand) {
  TempDir tmp;
  const std::string dir = tmp.Sub("data");
  const std::vector<Rigid3d> poses = RandomPoses(3);
  WriteVispFolder(dir, poses, "franka_");
  WriteFile(dir + "/chessboard-data.txt",
            "Chessboard\n9 x 6\nsquare size: 0.0236 m\n");
  const Rigid3d camera_from_target = RandomRigid(0.3);
  WriteFile(dir + "/pose_cPo_2.yaml", VispPoseYaml(camera_from_target));

  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportDataset("visp", dir, &d, &notes, &error)) << error;
  EXPECT_EQ(d.setup, Setup::kEyeInHand);
  ASSERT_EQ(d.samples.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const Sample& s = d.samples[i];
    EXPECT_EQ(s.id, std::to_string(i + 1));
    ASSERT_TRUE(s.base_from_flange.has_value());
    EXPECT_THAT(*s.base_from_flange, Rigid3Near(poses[i], kTight, kTight));
    EXPECT_TRUE(fs::path(s.image).is_absolute()) << s.image;
    EXPECT_TRUE(fs::exists(s.image)) << s.image;
    EXPECT_THAT(s.image, HasSubstr("franka_image-" + std::to_string(i + 1)));
  }
  EXPECT_FALSE(d.samples[0].camera_from_target.has_value());
  ASSERT_TRUE(d.samples[1].camera_from_target.has_value());
  EXPECT_THAT(*d.samples[1].camera_from_target,
              Rigid3Near(camera_from_target, kTight, kTight));

  // perspectiveProjWithDistortion wins; kud is OpenCV's k1.
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_EQ(d.camera->model, CameraModelType::kOpenCv);
  EXPECT_EQ(d.camera->fx, 605.5);
  EXPECT_EQ(d.camera->fy, 606.25);
  EXPECT_EQ(d.camera->cx, 321.5);
  EXPECT_EQ(d.camera->cy, 241.75);
  EXPECT_THAT(d.camera->distortion, ::testing::ElementsAre(-0.125, 0, 0, 0));
  EXPECT_EQ(d.camera->width, 8);
  EXPECT_EQ(d.camera->height, 6);

  ASSERT_TRUE(d.target.has_value());
  EXPECT_EQ(d.target->type, TargetType::kChessboard);
  EXPECT_EQ(d.target->cols, 9);
  EXPECT_EQ(d.target->rows, 6);
  EXPECT_DOUBLE_EQ(d.target->square, 0.0236);

  EXPECT_TRUE(AnyNoteHas(notes, "base_from_flange"));
  EXPECT_TRUE(AnyNoteHas(notes, "kdu"));
  EXPECT_TRUE(AnyNoteHas(notes, "metres"));
}

TEST(ImportVispTest, ProjectionWithDistortionMatchesOpenCvK1) {
  // ViSP: u = u0 + px * x * (1 + kud * r^2); our opencv model with
  // k1 = kud must project identically.
  CameraModel c;
  c.model = CameraModelType::kOpenCv;
  c.fx = 605.5;
  c.fy = 606.25;
  c.cx = 321.5;
  c.cy = 241.75;
  c.distortion = {-0.125, 0, 0, 0};
  const Eigen::Vector3d p(0.12, -0.07, 0.5);
  const double x = p.x() / p.z(), y = p.y() / p.z();
  const double factor = 1.0 + c.distortion[0] * (x * x + y * y);
  Eigen::Vector2d uv;
  ASSERT_TRUE(Project(c, p, &uv));
  EXPECT_NEAR(uv.x(), c.cx + c.fx * x * factor, 1e-9);
  EXPECT_NEAR(uv.y(), c.cy + c.fy * y * factor, 1e-9);
}

TEST(ImportVispTest, WithoutDistortionModelIsPinhole) {
  TempDir tmp;
  const std::string dir = tmp.Sub("data");
  WriteFile(dir + "/pose_fPe_4.yaml", VispPoseYaml(Rigid3d::Identity()));
  WriteFile(dir + "/camera.xml", R"(<root><camera><name>Camera</name>
    <model><type>perspectiveProjWithoutDistortion</type>
    <px>500</px><py>501</py><u0>300</u0><v0>200</v0></model>
    </camera></root>)");
  WriteFile(dir + "/board.cfg",
            "BoardSize_Width: 7\nBoardSize_Height: 5\nSquare_Size: 0.03\n"
            "Calibrate_Pattern: CHESSBOARD\n");
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportDataset("visp", dir, &d, &notes, &error)) << error;
  ASSERT_EQ(d.samples.size(), 1u);
  EXPECT_EQ(d.samples[0].id, "4");
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_EQ(d.camera->model, CameraModelType::kPinhole);
  EXPECT_TRUE(d.camera->distortion.empty());
  EXPECT_EQ(d.camera->fx, 500);
  ASSERT_TRUE(d.target.has_value());
  EXPECT_EQ(d.target->cols, 7);
  EXPECT_EQ(d.target->rows, 5);
  EXPECT_DOUBLE_EQ(d.target->square, 0.03);
  EXPECT_TRUE(AnyNoteHas(notes, "neither an image"));
}

TEST(ImportVispTest, AprilTagFolderIsEyeToHandWithAMarker) {
  TempDir tmp;
  const std::string dir = tmp.Sub("data-eye-to-hand");
  WriteVispFolder(dir, RandomPoses(2), "");
  WriteFile(dir + "/apriltag-data.txt", "36h11 Apriltag\nsize: 48 mm\n");
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportDataset("visp", dir, &d, &notes, &error)) << error;
  EXPECT_EQ(d.setup, Setup::kEyeToHand);
  ASSERT_TRUE(d.target.has_value());
  EXPECT_EQ(d.target->type, TargetType::kMarker);
  EXPECT_EQ(d.target->dictionary, "DICT_APRILTAG_36h11");
  EXPECT_DOUBLE_EQ(d.target->marker, 0.048);
  EXPECT_EQ(d.target->marker_id, 0);  // not in ViSP's files: the default
  EXPECT_TRUE(AnyNoteHas(notes, "--marker_id")) << notes.front();
  // Four corner ids, as detection of a marker target gives them.
  EXPECT_EQ(NumCorners(*d.target), 4);
}

TEST(ImportVispTest, AprilTagIdFromOptionsOrFile) {
  TempDir tmp;
  const std::string dir = tmp.Sub("data");
  WriteVispFolder(dir, RandomPoses(2), "");
  WriteFile(dir + "/apriltag-data.txt",
            "36h11 Apriltag\nsize: 0.05 m\ntag id: 10\n");
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportDataset("visp", dir, &d, &notes, &error)) << error;
  EXPECT_EQ(d.target->marker_id, 10);
  ImportOptions options;
  options.marker_id = 7;
  ASSERT_TRUE(ImportDataset("visp", dir, options, &d, &notes, &error))
      << error;
  EXPECT_EQ(d.target->marker_id, 7);

  // DICT_APRILTAG_36h11 has 587 ids (0..586).
  options.marker_id = 587;
  EXPECT_FALSE(ImportDataset("visp", dir, options, &d, &notes, &error));
  EXPECT_EQ(error, dir + "/apriltag-data.txt: tag id 587 is not in "
                         "DICT_APRILTAG_36h11 (ids 0..586)");
  options.marker_id = -1;
  EXPECT_FALSE(ImportDataset("visp", dir, options, &d, &notes, &error));
  EXPECT_EQ(error, "import: marker_id must be 0 or more");

  WriteFile(dir + "/apriltag-data.txt", "41h12 Apriltag\nsize: 0.05 m\n");
  EXPECT_FALSE(ImportDataset("visp", dir, &d, &notes, &error));
  EXPECT_EQ(error, dir + "/apriltag-data.txt: AprilTag family 41h12 has no "
                         "OpenCV dictionary (16h5, 25h9, 36h10 or 36h11)");
}

// ViSP's cMo is the pose of its tag frame (x left, y down, z out of the
// print); the marker target's frame has x right, y down, z into the print.
// The imported camera_from_target must map the marker's corners where ViSP's
// pose maps the same physical corners (ViSP's tag frame, corners listed as
// ViSP's apps list them: the tag's top-left at (s/2, -s/2)).
TEST(ImportVispTest, AprilTagCameraPosesMoveToTheMarkerFrame) {
  TempDir tmp;
  const std::string dir = tmp.Sub("data-eye-to-hand");
  const std::vector<Rigid3d> poses = RandomPoses(2);
  WriteVispFolder(dir, poses, "");
  WriteFile(dir + "/apriltag-data.txt", "36h11 Apriltag\nsize: 0.048 m\n");
  const std::vector<Rigid3d> cmo = RandomPoses(2);
  for (int i = 0; i < 2; ++i) {
    WriteFile(dir + "/pose_cPo_" + std::to_string(i + 1) + ".yaml",
              VispPoseYaml(cmo[i]));
  }
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportDataset("visp", dir, &d, &notes, &error)) << error;
  const double h = 0.024;
  // Printed top-left, top-right, bottom-right, bottom-left in ViSP's frame.
  const Eigen::Vector3d visp[4] = {{h, -h, 0}, {-h, -h, 0}, {-h, h, 0},
                                   {h, h, 0}};
  const std::vector<Eigen::Vector3d> ours = CornersInTarget(*d.target);
  ASSERT_EQ(ours.size(), 4u);
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(d.samples[i].camera_from_target.has_value());
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d expected = cmo[i] * visp[k];
      const Eigen::Vector3d got = *d.samples[i].camera_from_target * ours[k];
      EXPECT_LT((got - expected).norm(), 1e-9) << "view " << i << " corner "
                                               << k;
    }
  }
}

TEST(ImportVispTest, SetupOverride) {
  TempDir tmp;
  const std::string dir = tmp.Sub("data");
  WriteVispFolder(dir, RandomPoses(1), "");
  ImportOptions options;
  options.setup = Setup::kEyeToHand;
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportDataset("visp", dir, options, &d, &notes, &error)) << error;
  EXPECT_EQ(d.setup, Setup::kEyeToHand);
}

TEST(ImportVispTest, MalformedPoseNamesFileAndLine) {
  TempDir tmp;
  const std::string dir = tmp.Sub("data");
  WriteVispFolder(dir, RandomPoses(2), "");
  WriteFile(dir + "/pose_rPe_2.yaml",
            "rows: 6\ncols: 1\ndata:\n  - [0.1]\n  - [0.2]\n  - [abc]\n"
            "  - [0]\n  - [0]\n  - [0]\n");
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  EXPECT_FALSE(ImportDataset("visp", dir, &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("pose_rPe_2.yaml:6"));
  EXPECT_THAT(error, HasSubstr("abc"));
}

TEST(ImportVispTest, WrongNumberOfValuesAndBadXml) {
  TempDir tmp;
  const std::string dir = tmp.Sub("data");
  WriteFile(dir + "/pose_rPe_1.yaml", "rows: 6\ncols: 1\ndata:\n  - [0.1]\n");
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  EXPECT_FALSE(ImportDataset("visp", dir, &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("pose_rPe_1.yaml"));
  EXPECT_THAT(error, HasSubstr("6 values"));

  WriteFile(dir + "/pose_rPe_1.yaml", VispPoseYaml(Rigid3d::Identity()));
  WriteFile(dir + "/camera.xml",
            "<root>\n<camera>\n<model><px>1</py></model>\n</camera></root>");
  EXPECT_FALSE(ImportDataset("visp", dir, &d, &notes, &error));
  EXPECT_EQ(error, dir + "/camera.xml:3: XML error: closing tag does not "
                         "match the open element");
}

// tinyxml2 reads what a hand-edited camera file may hold: comments, the
// declaration, entities, CDATA and attributes; line numbers reach the
// messages.
TEST(ImportVispTest, CameraXmlThroughTinyxml2) {
  TempDir tmp;
  const std::string dir = tmp.Sub("data");
  WriteFile(dir + "/pose_rPe_1.yaml", VispPoseYaml(Rigid3d::Identity()));
  WriteFile(dir + "/camera.xml", R"(<?xml version="1.0" encoding="utf-8"?>
<!-- a comment <camera> -->
<root version="3">
  <camera><name>Cam &amp; co</name></camera>
  <camera kind="main">
    <name><![CDATA[Camera]]></name>
    <model>
      <type>perspectiveProjWithoutDistortion</type>
      <px>600</px> <py>601</py> <u0>320.5</u0> <v0>&#50;40</v0>
    </model>
  </camera>
</root>
)");
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportDataset("visp", dir, &d, &notes, &error)) << error;
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_EQ(d.camera->fx, 600.0);
  EXPECT_EQ(d.camera->fy, 601.0);
  EXPECT_EQ(d.camera->cx, 320.5);
  EXPECT_EQ(d.camera->cy, 240.0);  // &#50; is '2'
  EXPECT_TRUE(AnyNoteHas(notes, "used 'Camera'"));

  WriteFile(dir + "/camera.xml",
            "<root>\n<camera>\n<model>\n<px>abc</px>\n</model>\n"
            "</camera>\n</root>\n");
  EXPECT_FALSE(ImportDataset("visp", dir, &d, &notes, &error));
  EXPECT_EQ(error, dir + "/camera.xml:2: no perspectiveProjWithoutDistortion "
                         "or perspectiveProjWithDistortion <model>");
  WriteFile(dir + "/camera.xml", "<root>\n<camera>\n<px>1</px>\n");
  EXPECT_FALSE(ImportDataset("visp", dir, &d, &notes, &error));
  EXPECT_THAT(error, ::testing::StartsWith(dir + "/camera.xml:"));
  EXPECT_THAT(error, HasSubstr("XML error"));
  WriteFile(dir + "/camera.xml", "");
  EXPECT_FALSE(ImportDataset("visp", dir, &d, &notes, &error));
  EXPECT_THAT(error, ::testing::StartsWith(dir + "/camera.xml"));
}

TEST(ImportVispTest, EmptyFolderIsRefused) {
  TempDir tmp;
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  EXPECT_FALSE(ImportDataset("visp", tmp.Path(), &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("pose_rPe"));
}

}  // namespace
}  // namespace handeye
