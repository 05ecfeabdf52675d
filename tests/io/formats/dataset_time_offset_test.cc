// io/formats/dataset_io.h: the `time_offset` of a dataset made from streams
// (FORMATS.md "Time-stamped streams") reads, writes back exactly, and its
// refusals name the line and the key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/formats/dataset_io.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;

constexpr char kHead[] =
    "format: handeye-dataset/1\n"
    "setup: eye_in_hand\n";
constexpr char kSamples[] =
    "samples:\n"
    "  - {id: \"0\", base_from_flange: {t: [0, 0, 1], q_wxyz: [1, 0, 0, 0]},"
    " camera_from_target: {t: [0, 0, 0.5], q_wxyz: [0, 1, 0, 0]}}\n";

bool Parse(const std::string& text, Dataset* d, std::string* error) {
  std::vector<std::string> warnings;
  return ParseDataset(text, "/tmp/d.yaml", d, &warnings, error);
}

TEST(DatasetTimeOffsetTest, ReadsAndRoundTrips) {
  Dataset d;
  std::string error;
  ASSERT_TRUE(Parse(std::string(kHead) +
                        "units: {length: mm, angle: deg}\n"
                        "time_offset: {value_s: -0.0123456789, std_s: 4e-4, "
                        "method: \"fit\"}\n" +
                        kSamples,
                    &d, &error))
      << error;
  ASSERT_TRUE(d.time_offset.has_value());
  // Seconds whatever the file's length and angle units.
  EXPECT_EQ(d.time_offset->value_s, -0.0123456789);
  EXPECT_EQ(d.time_offset->std_s, 4e-4);
  EXPECT_EQ(d.time_offset->method, "fit");

  Dataset back;
  ASSERT_TRUE(Parse(DatasetToYaml(d), &back, &error)) << error;
  ASSERT_TRUE(back.time_offset.has_value());
  EXPECT_EQ(back.time_offset->value_s, d.time_offset->value_s);
  EXPECT_EQ(back.time_offset->std_s, d.time_offset->std_s);
  EXPECT_EQ(back.time_offset->method, "fit");

  ASSERT_TRUE(Parse(std::string(kHead) + kSamples, &d, &error)) << error;
  EXPECT_FALSE(d.time_offset.has_value());
  EXPECT_THAT(DatasetToYaml(d), ::testing::Not(HasSubstr("time_offset")));
  EXPECT_EQ(TimeOffsetText(TimeOffset{0.037, 0.0004, "m"}),
            "37.00 ms +- 0.40 ms (m)");
}

TEST(DatasetTimeOffsetTest, Refusals) {
  Dataset d;
  std::string error;
  EXPECT_FALSE(Parse(std::string(kHead) + "time_offset: 0.1\n" + kSamples, &d,
                     &error));
  EXPECT_THAT(error, HasSubstr("d.yaml:3"));
  EXPECT_THAT(error, HasSubstr("time_offset"));
  EXPECT_FALSE(Parse(std::string(kHead) + "time_offset: {std_s: 0.1}\n" +
                         kSamples,
                     &d, &error));
  EXPECT_THAT(error, HasSubstr("value_s"));
  EXPECT_FALSE(Parse(std::string(kHead) +
                         "time_offset: {value_s: 0, std_s: -1}\n" + kSamples,
                     &d, &error));
  EXPECT_THAT(error, HasSubstr("negative"));
  // An unknown key is reported like every other one: a warning, and the
  // file is read.
  std::vector<std::string> warnings;
  ASSERT_TRUE(ParseDataset(std::string(kHead) +
                               "time_offset: {value_s: 0, sigma: 1}\n" +
                               kSamples,
                           "/tmp/d.yaml", &d, &warnings, &error))
      << error;
  ASSERT_EQ(warnings.size(), 1u) << ::testing::PrintToString(warnings);
  EXPECT_THAT(warnings[0], HasSubstr("unknown key 'time_offset.sigma'"));
  ASSERT_TRUE(d.time_offset.has_value());
  EXPECT_EQ(d.time_offset->value_s, 0.0);
  // Beyond the bound of core/limits.h (a clock offset, not 1e300 s).
  EXPECT_FALSE(Parse(std::string(kHead) + "time_offset: {value_s: 1e300}\n" +
                         kSamples,
                     &d, &error));
  EXPECT_THAT(error, HasSubstr("key 'time_offset.value_s': must be at most "
                               "1e+06 s in size (a clock offset), got "
                               "1e+300"));
  EXPECT_FALSE(Parse(std::string(kHead) +
                         "time_offset: {value_s: 0, std_s: 2e6}\n" + kSamples,
                     &d, &error));
  EXPECT_THAT(error, HasSubstr("key 'time_offset.std_s': must be at most"));
}

}  // namespace
}  // namespace handeye
