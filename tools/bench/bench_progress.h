// How the bench's stages show their progress (tools/calib/progress.h): one
// line per stage on `out`, once the stage has run for `after_seconds`.
#ifndef HANDEYE_TOOLS_BENCH_BENCH_PROGRESS_H_
#define HANDEYE_TOOLS_BENCH_BENCH_PROGRESS_H_

#include <cstdio>

namespace handeye {

struct BenchProgress {
  bool enabled = false;
  double after_seconds = 2.0;
  std::FILE* out = stderr;
};

}  // namespace handeye

#endif  // HANDEYE_TOOLS_BENCH_BENCH_PROGRESS_H_
