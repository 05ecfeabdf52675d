#include "io/formats/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>

#include "io/formats/temp_files.h"

namespace handeye {
namespace {

std::string SystemError(int err) { return std::strerror(err); }

// ".<name>.tmp.<pid>.<counter><random>": hidden, unique per process and call.
std::string TempPathFor(const std::filesystem::path& target) {
  static std::atomic<unsigned> counter{0};
  static const unsigned salt = std::random_device{}();
  const std::filesystem::path dir = target.parent_path();
  const std::string name =
      "." + target.filename().string() + ".tmp." + std::to_string(::getpid()) +
      "." + std::to_string(counter++) + "." + std::to_string(salt % 100000u);
  return (dir / name).string();
}

bool WriteAll(int fd, const std::string& contents) {
  const char* data = contents.data();
  size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
  return true;
}

}  // namespace

bool WriteFileAtomically(const std::string& path,
                         const std::string& contents,
                         std::string* error) {
  return internal::WriteFileAtomicallyWithFault(
      path, contents, internal::AtomicWriteFault::kNone, error);
}

namespace internal {

bool WriteFileAtomicallyWithFault(const std::string& path,
                                  const std::string& contents,
                                  AtomicWriteFault fault,
                                  std::string* error) {
  using Fault = AtomicWriteFault;
  auto fail = [&](const std::string& what, int err) {
    if (error != nullptr) {
      *error = "cannot write '" + path + "': " + what + ": " + SystemError(err);
    }
    return false;
  };
  if (path.empty()) return fail("empty path", EINVAL);
  const std::filesystem::path target(path);
  if (target.filename().empty()) return fail("not a file name", EISDIR);
  std::string dir = target.parent_path().string();
  if (dir.empty()) dir = ".";

  // Keep the mode of a file being replaced.
  struct stat existing {};
  const bool exists = ::stat(path.c_str(), &existing) == 0;
  if (exists && S_ISDIR(existing.st_mode))
    return fail("is a directory", EISDIR);

  std::string temp;
  int fd = -1;
  for (int attempt = 0; attempt < 16 && fd < 0; ++attempt) {
    temp = TempPathFor(target);
    fd = fault == Fault::kCreate
             ? (errno = EACCES, -1)
             : ::open(
                   temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) {
    return fail("cannot create a temporary file in '" + dir + "'", errno);
  }
  // Removed by the handler should SIGINT / SIGTERM stop the process before
  // the rename.
  TempFileGuard guard(temp);
  // From here on every failure removes the temporary file.
  auto abandon = [&](const std::string& what, int err) {
    if (fd >= 0) ::close(fd);
    ::unlink(temp.c_str());
    return fail(what, err);
  };
  if (exists) (void)::fchmod(fd, existing.st_mode & 07777);
  if (fault == Fault::kWrite) return abandon("write failed", EIO);
  if (!WriteAll(fd, contents)) return abandon("write failed", errno);
  if (fault == Fault::kFsync) return abandon("fsync failed", EIO);
  if (::fsync(fd) != 0) return abandon("fsync failed", errno);
  const int fd_to_close = fd;
  fd = -1;
  if (::close(fd_to_close) != 0) return abandon("close failed", errno);
  if (fault == Fault::kRename) return abandon("rename failed", EIO);
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    return abandon("rename failed", errno);
  }
  // Make the rename itself durable. The new file is in place whatever
  // happens here, so a failure is not reported.
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    (void)::fsync(dir_fd);
    ::close(dir_fd);
  }
  return true;
}

}  // namespace internal
}  // namespace handeye
