#include "tools/calib/progress.h"

#include <utility>

namespace handeye {

ProgressLine::ProgressLine(std::string label, std::string unit, int total,
                           bool enabled, double after_seconds,
                           std::FILE* out)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      enabled_(enabled && out != nullptr),
      after_seconds_(after_seconds),
      out_(out),
      start_(std::chrono::steady_clock::now()) {}

ProgressLine::~ProgressLine() { Finish(); }

void ProgressLine::Update(int done) {
  if (!enabled_) return;
  const double seconds = std::chrono::duration<double>(
                             std::chrono::steady_clock::now() - start_)
                             .count();
  if (seconds < after_seconds_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (ended_ || done <= shown_done_) return;
  shown_done_ = done;
  std::fprintf(out_, "\r%s: %d/%d %s (%.0f s)", label_.c_str(), done, total_,
               unit_.c_str(), seconds);
  if (done >= total_) {
    std::fprintf(out_, "\n");
    ended_ = true;
  }
  std::fflush(out_);
}

void ProgressLine::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (shown_done_ < 0 || ended_) return;
  std::fprintf(out_, "\n");
  std::fflush(out_);
  ended_ = true;
}

bool ProgressLine::shown() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return shown_done_ >= 0;
}

}  // namespace handeye
