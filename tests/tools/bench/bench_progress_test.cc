// The bench stages' progress lines (tools/bench/bench_progress.h): each
// counts exactly the work its stage does, so the line ends at its total
// when the stage ends. The counts are derived here from what the stage
// returned (rows) or from the options (trials), not from the bench's own
// count.
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tools/bench/bench_accuracy.h"
#include "tools/bench/bench_speed.h"

namespace handeye {
namespace {

// Everything written to `file`.
std::string Contents(std::FILE* file) {
  std::fflush(file);
  std::rewind(file);
  std::string text;
  char buffer[256];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), file)) > 0) {
    text.append(buffer, n);
  }
  return text;
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos;
       at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

BenchProgress Immediate(std::FILE* file) {
  BenchProgress progress;
  progress.enabled = true;
  progress.after_seconds = 0.0;
  progress.out = file;
  return progress;
}

TEST(BenchProgress, SpeedLineCountsEveryRowAndEndsAtItsTotal) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  SpeedOptions options;
  options.sizes = {10};
  options.refine_views = {6};
  options.repeats = 1;
  options.detection = false;
  options.pipeline_views = 6;
  options.progress = Immediate(file);
  std::vector<SpeedRow> rows;
  std::string error;
  ASSERT_TRUE(RunSpeed(options, &rows, &error)) << error;
  // 5 closed forms + 7 OpenCV solvers at n = 10, 4 refinements and the
  // covariance at 6 views, the pipeline.
  ASSERT_EQ(rows.size(), 18u);
  const std::string text = Contents(file);
  const std::string total = std::to_string(rows.size());
  EXPECT_EQ(Count(text, "\rspeed: "), static_cast<int>(rows.size())) << text;
  EXPECT_NE(text.find("\rspeed: " + total + "/" + total + " cases ("),
            std::string::npos)
      << text;
  EXPECT_EQ(Count(text, "\n"), 1);
  EXPECT_EQ(text.back(), '\n');
  std::fclose(file);
}

TEST(BenchProgress, AccuracyLineCountsTheTrialsOfEveryConfiguration) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  AccuracyOptions options;
  options.trials = 2;
  options.robot_error_trials = 1;
  options.setups = {Setup::kEyeInHand};
  options.views = {10};
  options.pixel_noise = {0.3};
  options.robot_error = {false, true};
  options.threads = 2;
  options.progress = Immediate(file);
  std::vector<AccuracyRow> rows;
  std::string error;
  ASSERT_TRUE(RunAccuracy(options, &rows, &error)) << error;
  // 2 trials without robot error, 1 with.
  const std::string text = Contents(file);
  EXPECT_EQ(Count(text, "\raccuracy: "), 3) << text;
  EXPECT_NE(text.find("\raccuracy: 3/3 trials ("), std::string::npos) << text;
  EXPECT_EQ(Count(text, "\n"), 1);
  EXPECT_EQ(text.back(), '\n');
  std::fclose(file);
}

TEST(BenchProgress, QuietWhenDisabled) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  SpeedOptions options;
  options.sizes = {10};
  options.refine_views = {6};
  options.repeats = 1;
  options.detection = false;
  options.pipeline = false;
  options.progress = Immediate(file);
  options.progress.enabled = false;
  std::vector<SpeedRow> rows;
  std::string error;
  ASSERT_TRUE(RunSpeed(options, &rows, &error)) << error;
  EXPECT_EQ(Contents(file), "");
  std::fclose(file);
}

}  // namespace
}  // namespace handeye
