// The progress line of long stages (tools/calib/progress.h).
#include "tools/calib/progress.h"

#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace handeye {
namespace {

using testing::FileContents;

TEST(ProgressLine, RewritesOneLineAndEndsItAtTheTotal) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  {
    ProgressLine line("detect", "views", 3, true, 0.0, file);
    line.Update(1);
    line.Update(3);
    line.Update(2);  // late, from another thread: not shown
    EXPECT_TRUE(line.shown());
  }
  EXPECT_EQ(FileContents(file),
            "\rdetect: 1/3 views (0 s)\rdetect: 3/3 views (0 s)\n");
  std::fclose(file);
}

TEST(ProgressLine, QuietBeforeItsDelayAndWhenDisabled) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  {
    ProgressLine slow("detect", "views", 2, true, 1e6, file);
    slow.Update(1);
    slow.Update(2);
    EXPECT_FALSE(slow.shown());
    ProgressLine off("detect", "views", 2, false, 0.0, file);
    off.Update(2);
    EXPECT_FALSE(off.shown());
  }
  EXPECT_EQ(FileContents(file), "");
  std::fclose(file);
}

TEST(ProgressLine, AnUnfinishedLineIsEndedOnce) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  {
    ProgressLine line("detect", "views", 5, true, 0.0, file);
    line.Update(2);
    line.Finish();
    line.Update(4);  // after Finish: nothing more
  }
  EXPECT_EQ(FileContents(file), "\rdetect: 2/5 views (0 s)\n");
  std::fclose(file);
}

TEST(ProgressLine, UpdatesFromSeveralThreadsNeverGoBack) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  constexpr int kTotal = 200;
  {
    ProgressLine line("detect", "views", kTotal, true, 0.0, file);
    std::vector<std::thread> threads;
    for (int t = 0; t < 2; ++t) {
      threads.emplace_back([&line, t]() {
        for (int i = 1 + t; i <= kTotal; i += 2) line.Update(i);
      });
    }
    for (std::thread& t : threads) t.join();
  }
  const std::string text = FileContents(file);
  int last = 0;
  size_t pos = 0;
  while ((pos = text.find("\rdetect: ", pos)) != std::string::npos) {
    pos += 9;
    const int n = std::stoi(text.substr(pos));
    EXPECT_GT(n, last);
    last = n;
  }
  EXPECT_EQ(last, kTotal);
  EXPECT_EQ(text.back(), '\n');
}

}  // namespace
}  // namespace handeye
