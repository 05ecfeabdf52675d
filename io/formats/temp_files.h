// Temporary files removed when the process is interrupted: a handler for
// SIGINT, SIGTERM and SIGHUP (installed on first use, unless the signal was
// ignored) unlinks every registered path (unlink only: async-signal-safe),
// then lets the signal end the process as it would have. And a critical
// section that holds those signals back, so that a sequence of renames
// (tools/calib/result_files.cc) is not cut in its middle by one.
#ifndef HANDEYE_IO_FORMATS_TEMP_FILES_H_
#define HANDEYE_IO_FORMATS_TEMP_FILES_H_

#include <signal.h>

#include <string>

namespace handeye {

// Registers `path` for removal on SIGINT / SIGTERM / SIGHUP while it lives
// (64 at once at most, paths under 4096 bytes: beyond that a path is not
// registered, which only loses the cleanup). Thread-safe.
class TempFileGuard {
 public:
  explicit TempFileGuard(const std::string& path);
  ~TempFileGuard();
  TempFileGuard(const TempFileGuard&) = delete;
  TempFileGuard& operator=(const TempFileGuard&) = delete;

  // The path is no longer temporary (renamed into place, or removed).
  void Release();

 private:
  int slot_ = -1;
};

// Blocks SIGINT, SIGTERM and SIGHUP in the calling thread for its lifetime;
// one that arrives meanwhile is delivered when it ends (the process then
// stops with the work of the section complete).
class DeferInterrupts {
 public:
  DeferInterrupts();
  ~DeferInterrupts();
  DeferInterrupts(const DeferInterrupts&) = delete;
  DeferInterrupts& operator=(const DeferInterrupts&) = delete;

 private:
  sigset_t previous_;
};

}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_TEMP_FILES_H_
