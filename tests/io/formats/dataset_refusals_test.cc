// Refusals of the dataset reader that protect the solvers from input they
// would otherwise silently drop: observations outside the image.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/formats/dataset_io.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::SizeIs;

constexpr char kPath[] = "/data/set/dataset.yaml";

// A 640x480 camera and a 9x6 chessboard; one sample whose corners follow.
std::string WithCorners(const std::string& corners) {
  return std::string(R"(format: handeye-dataset/1
setup: eye_in_hand
camera:
  width: 640
  height: 480
  model: pinhole
  intrinsics: [500, 500, 320, 240]
target:
  type: chessboard
  cols: 9
  rows: 6
  square: 0.025
samples:
  - id: "s7"
    base_from_flange:
      t: [0.4, 0.1, 0.5]
      q_wxyz: [1, 0, 0, 0]
    corners: )") +
         corners + "\n";
}

struct Outcome {
  bool ok = false;
  std::string error;
  std::vector<std::string> warnings;
};

Outcome Parse(const std::string& text) {
  Outcome out;
  Dataset dataset;
  out.ok = ParseDataset(text, kPath, &dataset, &out.warnings, &out.error);
  return out;
}

TEST(DatasetRefusals, ACornerFarOutsideTheImageIsRefusedByName) {
  const Outcome out = Parse(WithCorners("[[0, 100, 100], [4, 1.0e6, 20]]"));
  EXPECT_FALSE(out.ok);
  EXPECT_THAT(out.error, HasSubstr(kPath));
  EXPECT_THAT(out.error, HasSubstr("sample \"s7\""));
  EXPECT_THAT(out.error, HasSubstr("corners[1]"));
  EXPECT_THAT(out.error, HasSubstr("corner 4 at (1e+06, 20)"));
  EXPECT_THAT(out.error, HasSubstr("640x480 image"));
  EXPECT_THAT(out.error, HasSubstr("2 px margin"));
  EXPECT_EQ(out.error.find('\n'), std::string::npos);  // one line
}

TEST(DatasetRefusals, TheMarginHoldsOnEveryBorder) {
  // The image spans [-0.5, 639.5] x [-0.5, 479.5]; the margin is 2 px.
  struct Case {
    const char* uv;
    bool refused;
  };
  const Case cases[] = {
      {"-2.4, 10", false},  {"-2.6, 10", true},  {"641.4, 10", false},
      {"641.6, 10", true},  {"10, -2.4", false}, {"10, -2.6", true},
      {"10, 481.4", false}, {"10, 481.6", true}, {"-1e300, -1e300", true},
  };
  for (const Case& c : cases) {
    const Outcome out =
        Parse(WithCorners(std::string("[[3, ") + c.uv + "]]"));
    EXPECT_EQ(out.ok, !c.refused) << c.uv << ": " << out.error;
    if (c.refused) {
      EXPECT_THAT(out.error, HasSubstr("corner 3 at (")) << c.uv;
    } else {
      // Inside the margin: read, with a warning naming the corner.
      ASSERT_THAT(out.warnings, SizeIs(1)) << c.uv;
      EXPECT_THAT(out.warnings[0], HasSubstr("corner 3 at (")) << c.uv;
      EXPECT_THAT(out.warnings[0], HasSubstr("sample \"s7\"")) << c.uv;
    }
  }
}

TEST(DatasetRefusals, CornersInsideTheImageGiveNoWarning) {
  const Outcome out =
      Parse(WithCorners("[[0, -0.5, -0.5], [1, 639.5, 479.5], [2, 320, 240]]"));
  EXPECT_TRUE(out.ok) << out.error;
  EXPECT_THAT(out.warnings, IsEmpty());
}

}  // namespace
}  // namespace handeye
