// Hostile input, run as a user runs the command: every case ends as README
// "Bad input: every refusal" says: exit code 2 and one line naming the
// file, sample, key or flag and what is wrong (with the bound, when a bound
// was passed), never a crash, a hang or a silent acceptance. Each command
// runs under `timeout`, so that a reader that blocks fails the test instead
// of hanging it.
#include <sys/stat.h>
#include <sys/types.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "io/vision/image_file.h"
#include "tests/tools/cli/cli_test_util.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

class HostileInput : public testing::CliTest {
 protected:
  HostileInput() : CliTest("hostile_input") {}

  // `handeye args` with a 60 s limit (exit 124 when it had to be stopped).
  testing::RunResult Handeye(const std::string& args) const {
    const std::string out = Path("stdout.txt"), err = Path("stderr.txt");
    const std::string command = "timeout 60 " + std::string(HANDEYE_BINARY) +
                                " " + args + " >" + out + " 2>" + err;
    const int status = std::system(command.c_str());
    testing::RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = testing::ReadAll(out);
    r.err = testing::ReadAll(err);
    return r;
  }
  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name), std::ios::binary) << text;
  }
  // A dataset with one camera, a 9x6 chessboard and `samples` (YAML text
  // of the list's entries); `camera` replaces the camera's mapping.
  std::string Dataset(const std::string& samples,
                      const std::string& camera =
                          "{width: 640, height: 480, model: pinhole, "
                          "intrinsics: [500, 500, 319.5, 239.5]}",
                      const std::string& extra = "") const {
    return "format: handeye-dataset/1\nsetup: eye_in_hand\ncamera: " +
           camera +
           "\ntarget: {type: chessboard, cols: 9, rows: 6, square: 0.025}\n" +
           extra + "samples:\n" + samples;
  }
  static std::string PoseSample(const std::string& id) {
    return "  - {id: \"" + id +
           "\", base_from_flange: {t: [0.5, 0, 0.4], q_wxyz: [1, 0, 0, 0]}, "
           "camera_from_target: {t: [0, 0, 0.5], q_wxyz: [0, 1, 0, 0]}}\n";
  }
  // calibrate on `dataset` (written as ds.yaml): the run.
  testing::RunResult Calibrate(const std::string& dataset) const {
    Write("ds.yaml", dataset);
    return Handeye("calibrate --dataset=" + Path("ds.yaml") +
                   " --out=" + Path("out"));
  }
  void ExpectRefused(const testing::RunResult& r, const std::string& what) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr(what));
    EXPECT_THAT(r.err, Not(HasSubstr("terminate")));
    EXPECT_FALSE(fs::exists(Path("out/result.yaml")));
  }

};

// --- A. sizes that used to crash or overflow --------------------------------

TEST_F(HostileInput, AHugeTargetIsRefusedWithTheBound) {
  std::string dataset = Dataset(PoseSample("001"));
  dataset.replace(dataset.find("cols: 9, rows: 6"), 16,
                  "cols: 100000, rows: 100000");
  ExpectRefused(Calibrate(dataset),
                "key 'target.cols': expected at most 1000 inner corners, got "
                "100000");
  dataset.replace(dataset.find("cols: 100000, rows: 100000"), 26,
                  "cols: 50000, rows: 50000");
  ExpectRefused(Calibrate(dataset), "expected at most 1000 inner corners");
}

TEST_F(HostileInput, AHugeSimulatedBoardIsRefusedWithTheBound) {
  const auto r = Handeye("simulate --board_cols=50000 --board_rows=50000 --out=" +
                         Path("sim"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("at most 1000"));
  EXPECT_FALSE(fs::exists(Path("sim/dataset.yaml")));
}

// --- B. memory and time -----------------------------------------------------

TEST_F(HostileInput, AnOversizedDatasetIsRefusedBeforeItIsRead) {
  // 200 MB (sparse: no disk used) with a fault at line 3.
  Write("big.yaml", "format: handeye-dataset/1\nsetup: eye_on_hand\n");
  fs::resize_file(Path("big.yaml"), 200u << 20);
  const auto r = Handeye("calibrate --dataset=" + Path("big.yaml") +
                         " --out=" + Path("out"));
  ExpectRefused(r, "big.yaml: cannot read: the file holds 200 MiB, more "
                   "than the 16 MiB an input file may hold");
}

TEST_F(HostileInput, ADatasetWithTooManyNodesIsRefusedNamingTheBound) {
  std::string list(2 * 2'100'000, ',');
  for (size_t i = 0; i < list.size(); i += 2) list[i] = '0';
  list.back() = ']';
  Write("ds.yaml", Dataset(PoseSample("001")) + "extra: [" + list + "\n");
  const auto r = Handeye("calibrate --dataset=" + Path("ds.yaml") +
                         " --out=" + Path("out"));
  ExpectRefused(r, "more than 2000000 YAML nodes");
}

TEST_F(HostileInput, AFifoAsTheDatasetIsRefusedWithoutBlocking) {
  ASSERT_EQ(::mkfifo(Path("fifo.yaml").c_str(), 0600), 0);
  const auto r = Handeye("calibrate --dataset=" + Path("fifo.yaml") +
                         " --out=" + Path("out"));
  ExpectRefused(r, "fifo.yaml: cannot read: not a regular file (a FIFO");
  const auto d = Handeye("detect --dataset=/dev/zero --out=" + Path("out"));
  ExpectRefused(d, "/dev/zero: cannot read: not a regular file (a device");
}

TEST_F(HostileInput, PlanFlagsAboveTheirBoundAreRefused) {
  Write("ds.yaml", Dataset(PoseSample("001")));
  for (const char* flag : {"--samples=10000000", "--count=10000000"}) {
    const auto r = Handeye("plan --dataset=" + Path("ds.yaml") + " " + flag +
                           " --out=" + Path("out"));
    EXPECT_EQ(r.exit_code, 2) << flag << r.err;
    EXPECT_THAT(r.err, HasSubstr("must be at most 100000, got 10000000"));
  }
}

TEST_F(HostileInput, CountFlagsAboveTheirBoundAreRefused) {
  for (const std::string& args : std::vector<std::string>{
           "bench --accuracy --trials=10000000",
           "bench --speed --sizes=10,10000000",
        "simulate --views=10000000 --out=" + Path("sim"),
        "import --from=streams --robot=r.csv --camera=c.csv "
        "--max_samples=10000000 --out=" + Path("o")}) {
    const auto r = Handeye(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("100000")) << args;
  }
}

// --- C. accepted silently before --------------------------------------------

TEST_F(HostileInput, ANonUtf8SampleIdIsRefusedNamingTheSample) {
  ExpectRefused(Calibrate(Dataset(PoseSample("a\xff\xfe"))),
                "sample #1: key 'id': not valid UTF-8 (byte 0xFF at offset "
                "1)");
}

TEST_F(HostileInput, JointsBesideBaseFromFlangeAreRefused) {
  const std::string sample =
      "  - {id: \"001\", joints: [0, 0, 0, 0, 0, 0], base_from_flange: {t: "
      "[0.5, 0, 0.4], q_wxyz: [1, 0, 0, 0]}, camera_from_target: {t: [0, 0, "
      "0.5], q_wxyz: [0, 1, 0, 0]}}\n";
  ExpectRefused(Calibrate(Dataset(sample, "{width: 640, height: 480, "
                                          "intrinsics: [500, 500, 320, 240]}",
                                  "robot: paper\n")),
                "sample \"001\": key 'joints': give either "
                "'base_from_flange' (a pose) or 'joints', not both");
}

TEST_F(HostileInput, AnImageOfAnotherSizeThanTheCameraIsRefusedNamingIt) {
  std::string error;
  ASSERT_TRUE(WritePngFile(Path("big.png"),
                           cv::Mat(1200, 1600, CV_8UC1, cv::Scalar(128)),
                           &error))
      << error;
  std::string samples;
  for (const char* id : {"001", "002", "003", "004"}) {
    samples += "  - {id: \"" + std::string(id) +
               "\", image: big.png, base_from_flange: {t: [0.5, 0, 0.4], "
               "q_wxyz: [1, 0, 0, 0]}}\n";
  }
  ExpectRefused(Calibrate(Dataset(samples,
                                  "{width: 800, height: 600, model: pinhole, "
                                  "intrinsics: [500, 500, 399.5, 299.5]}")),
                "sample \"001\": image '" + Path("big.png") +
                    "' is 1600x1200 pixels, the camera is 800x600");
}

TEST_F(HostileInput, ATimeOffsetBeyondItsBoundIsRefused) {
  ExpectRefused(Calibrate(Dataset(PoseSample("001"),
                                  "{width: 640, height: 480, intrinsics: "
                                  "[500, 500, 320, 240]}",
                                  "time_offset: {value_s: 1e300}\n")),
                "key 'time_offset.value_s': must be at most 1e+06 s in size "
                "(a clock offset), got 1e+300");
}

TEST_F(HostileInput, AnImageWidthBeyondItsBoundIsRefused) {
  ExpectRefused(Calibrate(Dataset(PoseSample("001"),
                                  "{width: 2000000000, height: 480}")),
                "key 'camera.width': must be at most 65536 pixels, got "
                "2000000000");
}

TEST_F(HostileInput, ADetectionsCameraMatrixWithAWrongLastRowIsRefused) {
  const std::string head =
      "image_size: [640, 480]\n"
      "object_points: [[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0], [0.1, 0.1, 0]]\n";
  const std::string view =
      "views:\n  - {id: \"0\", image_points: [[10, 10], [20, 10], [10, 20], "
      "[20, 20]], gripper2base: {rvec: [0, 0, 0], tvec: [0, 0, 0]}";
  Write("bad_k.yaml", head +
                          "camera_matrix: [[500, 0, 320], [0, 500, 240], [0, "
                          "1, 1]]\n" +
                          view + "}\n");
  auto r = Handeye("import --from=detections --in=" + Path("bad_k.yaml") +
                   " --out=" + Path("out"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("camera_matrix"));
  EXPECT_THAT(r.err, HasSubstr("last row [0, 0, 1]"));
  // Both directions of the hand pose in one view.
  Write("both.yaml", head +
                         "camera_matrix: [[500, 0, 320], [0, 500, 240], [0, "
                         "0, 1]]\n" +
                         view +
                         ", base2gripper: {rvec: [0, 0, 0], tvec: [0, 0, "
                         "0]}}\n");
  r = Handeye("import --from=detections --in=" + Path("both.yaml") +
              " --out=" + Path("out"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("both 'gripper2base' and 'base2gripper'"));
  EXPECT_FALSE(fs::exists(Path("out/dataset.yaml")));
}

TEST_F(HostileInput, AFrameCountThatIsNotThePairCountIsRefused) {
  std::string text = "%YAML:1.0\n---\nframeCount: 10\n";
  const std::string eye =
      "   rows: 4\n   cols: 4\n   dt: d\n   data: [1, 0, 0, 0, 0, 1, 0, 0, "
      "0, 0, 1, 0, 0, 0, 0, 1]\n";
  for (int i = 0; i < 8; ++i) {
    for (const char* series : {"T1_", "T2_"}) {
      text += series + std::to_string(i) + ": !!opencv-matrix\n" + eye;
    }
  }
  Write("pairs.yml", text);
  const auto r = Handeye("import --from=opencv_pairs --in=" +
                         Path("pairs.yml") + " --out=" + Path("out"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("'frameCount: 10' but the file holds 8 pairs"));
  EXPECT_FALSE(fs::exists(Path("out/dataset.yaml")));
}

// --- D. messages that named the wrong cause ---------------------------------

TEST_F(HostileInput, AnImplausiblePrincipalPointIsNamed) {
  ExpectRefused(Calibrate(Dataset(PoseSample("001"),
                                  "{width: 640, height: 480, model: pinhole, "
                                  "intrinsics: [500, 500, -1e6, 240]}")),
                "key 'camera.intrinsics': the principal point (cx, cy) = "
                "(-1e+06, 240) is implausible for a 640x480 image");
}

TEST_F(HostileInput, AnImplausibleTranslationIsNamed) {
  ExpectRefused(
      Calibrate(Dataset(
          "  - {id: \"001\", base_from_flange: {t: [1e300, 0, 0.4], q_wxyz: "
          "[1, 0, 0, 0]}, camera_from_target: {t: [0, 0, 0.5], q_wxyz: [0, "
          "1, 0, 0]}}\n")),
      "sample \"001\": key 'base_from_flange': implausible translation: a "
      "component of 1e+300 m");
}

TEST_F(HostileInput, AnImagePathThatIsADirectoryIsNamedSo) {
  fs::create_directories(Path("imgdir"));
  ExpectRefused(Calibrate(Dataset(
                    "  - {id: \"001\", image: imgdir, base_from_flange: {t: "
                    "[0.5, 0, 0.4], q_wxyz: [1, 0, 0, 0]}}\n")),
                "key 'image': file 'imgdir' is a directory");
}

TEST_F(HostileInput, AUrdfFaultIsNamedByItsJoint) {
  const std::string head =
      "<?xml version=\"1.0\"?>\n<robot name=\"arm\">\n"
      "  <link name=\"base\"/>\n  <link name=\"l1\"/>\n  <link name=\"tool0\"/>\n"
      "  <joint name=\"j1\" type=\"revolute\">\n    <parent link=\"base\"/>\n"
      "    <child link=\"l1\"/>\n    <origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/>\n"
      "    <axis xyz=\"0 0 1\"/>\n"
      "    <limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/>\n"
      "  </joint>\n";
  const std::string j2 =
      "  <joint name=\"j2\" type=\"revolute\">\n    <parent link=\"l1\"/>\n"
      "    <child link=\"CHILD\"/>\n    <origin xyz=\"ORIGIN\" rpy=\"0 0 0\"/>\n"
      "    <axis xyz=\"0 1 0\"/>\n"
      "    <limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/>\n"
      "  </joint>\n</robot>\n";
  const auto urdf = [&](const std::string& child, const std::string& origin) {
    std::string text = head + j2;
    text.replace(text.find("CHILD"), 5, child);
    text.replace(text.find("ORIGIN"), 6, origin);
    return text;
  };
  const std::string dataset = Dataset(
      "  - {id: \"001\", joints: [0, 0], camera_from_target: {t: [0, 0, 0.5], "
      "q_wxyz: [0, 1, 0, 0]}}\n",
      "{width: 640, height: 480, intrinsics: [500, 500, 320, 240]}",
      "robot: {urdf: arm.urdf, base_link: base, tip_link: tool0}\n");
  Write("arm.urdf", urdf("tool9", "0 0 0.2"));
  ExpectRefused(Calibrate(dataset),
                "joint 'j2': child link 'tool9' is not a link of the URDF");
  Write("arm.urdf", urdf("tool0", "0 nan 0.2"));
  ExpectRefused(Calibrate(dataset),
                "joint 'j2': origin xyz '0 nan 0.2': expected 3 finite "
                "numbers");
  // A joint back from the tip to the base closes a cycle (urdfdom accepts
  // it, then leaks the model); one back to l1 gives l1 two parents.
  const auto closing = [&](const std::string& child) {
    std::string text = urdf("tool0", "0 0 0.2");
    text.insert(text.find("</robot>"),
                "  <joint name=\"j3\" type=\"fixed\">\n"
                "    <parent link=\"tool0\"/>\n    <child link=\"" +
                    child + "\"/>\n  </joint>\n");
    return text;
  };
  Write("arm.urdf", closing("base"));
  ExpectRefused(Calibrate(dataset),
                "the joints form a cycle through link 'base'");
  Write("arm.urdf", closing("l1"));
  ExpectRefused(Calibrate(dataset),
                "joint 'j3': link 'l1' is already the child of another joint");
}

TEST_F(HostileInput, StreamStampsInMillisecondsAreNamedSo) {
  std::string robot, camera;
  for (int i = 0; i <= 3000; ++i) {  // 100 Hz for 30 s, stamped in ms
    const double a = 0.001 * i;
    robot += std::to_string(10 * i) + ",0.5,0,0.4," +
             std::to_string(std::sin(a)) + ",0,0," +
             std::to_string(std::cos(a)) + "\n";
    if (i % 3 == 0) {
      camera += std::to_string(10 * i) + ",0,0,0.5,0,0," +
                std::to_string(std::sin(a)) + "," +
                std::to_string(std::cos(a)) + "\n";
    }
  }
  Write("robot.csv", robot);
  Write("camera.csv", camera);
  const auto r = Handeye("import --from=streams --robot=" + Path("robot.csv") +
                         " --camera=" + Path("camera.csv") + " --out=" +
                         Path("out"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("the stamps look like milliseconds"));
  EXPECT_FALSE(fs::exists(Path("out/dataset.yaml")));
}

TEST_F(HostileInput, AnOutputThatCannotBeWrittenIsExitCode2) {
  Write("file", "x");
  for (const std::string out : {Path("file"), Path("file") + "/sub"}) {
    const auto r = Handeye("calibrate --views=8 --out=" + out);
    EXPECT_EQ(r.exit_code, 2) << out << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(Path("file")));
  }
  EXPECT_EQ(testing::ReadAll(Path("file")), "x");
}

}  // namespace
}  // namespace handeye
