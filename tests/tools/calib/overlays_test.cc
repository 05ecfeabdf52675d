// The residual overlays drawn on the images detection kept
// (tools/calib/calibrate_outputs.h, io/vision/image_store.h): no image is
// decoded a second time.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/vision/image_file.h"
#include "io/vision/image_store.h"
#include "tools/calib/calibrate_outputs.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;

TEST(ImageStore, KeepsImagesWithinItsBudget) {
  ImageStore store(100);
  const cv::Mat a(10, 10, CV_8UC1, cv::Scalar(7));
  const cv::Mat b(10, 10, CV_8UC1, cv::Scalar(9));
  EXPECT_TRUE(store.Put("a", a));
  EXPECT_FALSE(store.Put("b", b));  // 200 bytes > 100
  EXPECT_FALSE(store.Put("a", b));  // already there
  EXPECT_EQ(store.size(), 1u);
  ASSERT_FALSE(store.Find("a").empty());
  EXPECT_EQ(store.Find("a").at<unsigned char>(3, 3), 7);
  EXPECT_TRUE(store.Find("b").empty());
}

// The sample's image file does not exist: with the kept image the overlay
// is drawn all the same (it was not read from the file), without it the
// file's absence is the warning.
TEST(WriteOverlays, DrawsOnTheKeptImageWithoutReadingTheFile) {
  const fs::path dir = fs::path(::testing::TempDir()) /
                       ("overlays_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  Dataset dataset;
  Sample sample;
  sample.id = "v0";
  sample.image = (dir / "absent.png").string();
  dataset.samples.push_back(sample);
  ReportData report;
  CornerResidual c;
  c.sample_id = "v0";
  c.u = 20.0;
  c.v = 15.0;
  c.du = 0.3;
  c.dv = -0.2;
  report.corners.push_back(c);

  std::vector<std::string> warnings;
  EXPECT_EQ(WriteOverlays(dataset, "", report, dir.string(), &warnings), 0);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("absent.png"), std::string::npos) << warnings[0];

  ImageStore store;
  ASSERT_TRUE(store.Put("v0", cv::Mat(48, 64, CV_8UC1, cv::Scalar(128))));
  warnings.clear();
  std::string out;
  EXPECT_EQ(WriteOverlays(dataset, "", report, dir.string(), &warnings, &out,
                          &store),
            1);
  EXPECT_TRUE(warnings.empty());
  cv::Mat drawn;
  std::string error;
  ASSERT_TRUE(ReadImageFile((fs::path(out) / "v0.png").string(),
                            ImageChannels::kBgr, &drawn, &error))
      << error;
  EXPECT_EQ(drawn.cols, 64);
  EXPECT_EQ(drawn.rows, 48);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace handeye
