// Atomic file replacement: a reader (or a crash) sees either the old file or
// the complete new one, never a partial file (io/formats/FORMATS.md: "A failed run never
// leaves a partial result.yaml"). Every writer of io/ goes through here.
#ifndef HANDEYE_IO_FORMATS_ATOMIC_FILE_H_
#define HANDEYE_IO_FORMATS_ATOMIC_FILE_H_

#include <string>

namespace handeye {

// Writes `contents` to a new temporary file in the directory of `path`
// (same file system, so the rename is atomic), fsyncs it, renames it over
// `path` and fsyncs the directory. An existing file keeps its permission
// bits; a new one gets 0666 minus the umask.
//
// Fails (returns false, sets *error to one line naming the path and the
// system's reason) when the directory does not exist or is not writable,
// the disk is full, or `path` is a directory. On failure the temporary file
// is removed and any existing file at `path` is left untouched.
bool WriteFileAtomically(const std::string& path,
                         const std::string& contents,
                         std::string* error);

namespace internal {

// Test hook: makes the given step fail as if the system call had failed, so
// tests can check that nothing is left behind at every stage.
enum class AtomicWriteFault { kNone, kCreate, kWrite, kFsync, kRename };

bool WriteFileAtomicallyWithFault(const std::string& path,
                                  const std::string& contents,
                                  AtomicWriteFault fault,
                                  std::string* error);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_ATOMIC_FILE_H_
