// One progress line on a stream (stderr by default) for a stage that runs
// long: "detect: 40/200 views (3 s)", rewritten in place ('\r') as work
// is done, shown only once the stage has run for `after_seconds`, and
// ended with a newline when the last item is done (or by Finish). Quiet
// stages print nothing. Update may be called from several threads.
#ifndef HANDEYE_TOOLS_CALIB_INTERNAL_PROGRESS_H_
#define HANDEYE_TOOLS_CALIB_INTERNAL_PROGRESS_H_

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace handeye {

class ProgressLine {
 public:
  // `label` starts the line ("detect"), `unit` follows the counts
  // ("views"). `enabled` false: prints nothing at all.
  ProgressLine(std::string label, std::string unit, int total,
               bool enabled = true, double after_seconds = 2.0,
               std::FILE* out = stderr);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  // `done` of the total are finished (counts may arrive out of order from
  // several threads: the line never goes backwards).
  void Update(int done);
  // Ends the line (a newline) if anything was printed and it is not ended.
  void Finish();
  // Whether anything was printed.
  bool shown() const;

 private:
  const std::string label_, unit_;
  const int total_;
  const bool enabled_;
  const double after_seconds_;
  std::FILE* const out_;
  const std::chrono::steady_clock::time_point start_;
  mutable std::mutex mutex_;
  int shown_done_ = -1;
  bool ended_ = false;
};

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_INTERNAL_PROGRESS_H_
