// dataset.yaml's camera.calibrated_from and camera.covariance
// (core/intrinsics_provenance.h): written and read back exactly, a file
// without them still read, and malformed ones refused naming the key.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/formats/dataset_io.h"

namespace handeye {
namespace {

const char kHead[] =
    "format: handeye-dataset/1\n"
    "setup: eye_in_hand\n"
    "camera:\n"
    "  width: 640\n"
    "  height: 480\n"
    "  model: pinhole\n"
    "  intrinsics: [500, 501, 320, 240]\n";
const char kSamples[] =
    "samples:\n"
    "  - id: \"1\"\n"
    "    base_from_flange: {t: [0, 0, 0], q_wxyz: [1, 0, 0, 0]}\n"
    "    camera_from_target: {t: [0, 0, 1], q_wxyz: [1, 0, 0, 0]}\n";

bool Parse(const std::string& camera_keys, Dataset* dataset,
           std::string* error) {
  std::vector<std::string> warnings;
  const bool ok = ParseDataset(std::string(kHead) + camera_keys + kSamples,
                               "d.yaml", dataset, &warnings, error);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  return ok;
}

TEST(CameraProvenance, RoundTripsExactly) {
  Dataset d;
  std::string error;
  ASSERT_TRUE(Parse("", &d, &error)) << error;
  EXPECT_FALSE(d.camera_provenance.has_value());
  IntrinsicsProvenance p;
  p.calibrated_from = kCalibratedFromViews;
  p.labels = {"camera.fx", "camera.fy", "camera.cx", "camera.cy"};
  p.covariance.resize(4, 4);
  p.covariance << 2.25, 1.1, 0.1, -0.2, 1.1, 2.5, 0.0, 0.3, 0.1, 0.0, 0.81,
      0.01, -0.2, 0.3, 0.01, 0.64;
  d.camera_provenance = p;
  Dataset back;
  std::vector<std::string> warnings;
  ASSERT_TRUE(ParseDataset(DatasetToYaml(d), "d.yaml", &back, &warnings,
                           &error))
      << error;
  EXPECT_TRUE(warnings.empty());
  ASSERT_TRUE(back.camera_provenance.has_value());
  EXPECT_TRUE(back.camera_provenance->FromViews());
  EXPECT_EQ(back.camera_provenance->labels, p.labels);
  EXPECT_EQ(back.camera_provenance->covariance, p.covariance);
  EXPECT_DOUBLE_EQ(back.camera->fx, 500.0);
}

TEST(CameraProvenance, CovarianceWithoutSourceIsGiven) {
  Dataset d;
  std::string error;
  ASSERT_TRUE(Parse("  covariance: {labels: [camera.fx], matrix: [[4]]}\n",
                    &d, &error))
      << error;
  ASSERT_TRUE(d.camera_provenance.has_value());
  EXPECT_FALSE(d.camera_provenance->FromViews());
  EXPECT_TRUE(d.camera_provenance->HasCovariance());
  EXPECT_DOUBLE_EQ(d.camera_provenance->covariance(0, 0), 4.0);
}

TEST(CameraProvenance, MalformedIsRefusedNamingTheKey) {
  const struct {
    const char* keys;
    const char* expected;
  } cases[] = {
      {"  calibrated_from: images\n", "camera.calibrated_from"},
      {"  covariance: {labels: [fx], matrix: [[4]]}\n",
       "camera.covariance.labels[0]"},
      {"  covariance: {labels: [camera.fx, camera.fx], matrix: [[4, 0], [0, "
       "4]]}\n",
       "named twice"},
      {"  covariance: {labels: [camera.fx, camera.fy], matrix: [[4, 0]]}\n",
       "camera.covariance.matrix"},
      {"  covariance: {labels: [camera.fx, camera.fy], matrix: [[4, 1], [0, "
       "4]]}\n",
       "not symmetric"},
      {"  covariance: {labels: [camera.fx], matrix: [[-1]]}\n", "negative"},
  };
  for (const auto& c : cases) {
    Dataset d;
    std::string error;
    EXPECT_FALSE(Parse(c.keys, &d, &error)) << c.keys;
    EXPECT_NE(error.find(c.expected), std::string::npos)
        << c.keys << " -> " << error;
  }
}

}  // namespace
}  // namespace handeye
