// The bench stages' progress lines (tools/bench/bench_progress.h): each
// counts exactly the work its stage does, so the line ends at its total
// when the stage ends. The counts are derived here from what the stage
// returned (rows) or from the options (trials), not from the bench's own
// count.
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/test_util.h"
#include "tools/bench/bench_accuracy.h"
#include "tools/bench/bench_speed.h"

namespace handeye {
namespace {

using testing::FileContents;

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos;
       at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

// `text` is one progress line rewritten `updates` times, ending (with its
// only newline) at "<label>: total/total <unit> (".
void ExpectLineEndsAtTotal(const std::string& text, const std::string& label,
                           const std::string& unit, int updates, int total) {
  EXPECT_EQ(Count(text, "\r" + label + ": "), updates) << text;
  const std::string end = std::to_string(total);
  EXPECT_NE(text.find("\r" + label + ": " + end + "/" + end + " " + unit +
                      " ("),
            std::string::npos)
      << text;
  EXPECT_EQ(Count(text, "\n"), 1);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
}

BenchProgress Immediate(std::FILE* file) {
  BenchProgress progress;
  progress.enabled = true;
  progress.after_seconds = 0.0;
  progress.out = file;
  return progress;
}

// A small speed run: n = 10, 6 views, one repeat, no detection.
SpeedOptions SmallSpeed(std::FILE* file) {
  SpeedOptions options;
  options.sizes = {10};
  options.refine_views = {6};
  options.repeats = 1;
  options.detection = false;
  options.pipeline_views = 6;
  options.diagnose_views = 6;
  options.progress = Immediate(file);
  return options;
}

TEST(BenchProgress, SpeedLineCountsEveryRowAndEndsAtItsTotal) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  const SpeedOptions options = SmallSpeed(file);
  std::vector<SpeedRow> rows;
  std::string error;
  ASSERT_TRUE(RunSpeed(options, &rows, &error)) << error;
  // 5 closed forms + 7 OpenCV solvers at n = 10, 4 refinements and the
  // covariance at 6 views, the pipeline, the diagnosis.
  ASSERT_EQ(rows.size(), 19u);
  const int total = static_cast<int>(rows.size());
  ExpectLineEndsAtTotal(FileContents(file), "speed", "cases", total, total);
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
  ExpectLineEndsAtTotal(FileContents(file), "accuracy", "trials", 3, 3);
  std::fclose(file);
}

TEST(BenchProgress, QuietWhenDisabled) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  SpeedOptions options = SmallSpeed(file);
  options.pipeline = false;
  options.progress.enabled = false;
  std::vector<SpeedRow> rows;
  std::string error;
  ASSERT_TRUE(RunSpeed(options, &rows, &error)) << error;
  EXPECT_EQ(FileContents(file), "");
  std::fclose(file);
}

}  // namespace
}  // namespace handeye
