#include "io/formats/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace handeye {

std::string ByteCountText(std::int64_t bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
  int unit = 0;
  double value = static_cast<double>(bytes);
  while (value >= 1024.0 && unit < 4) {
    value /= 1024.0;
    ++unit;
  }
  char buffer[48];
  if (unit == 0 || value == static_cast<double>(static_cast<std::int64_t>(value))) {
    std::snprintf(buffer, sizeof(buffer), "%lld %s",
                  static_cast<long long>(value), units[unit]);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.1f %s", value, units[unit]);
  }
  return buffer;
}

bool ReadInputFile(const std::string& path, std::int64_t max_bytes,
                   std::string* contents, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = path + ": cannot read: " + why;
    return false;
  };
  // O_NONBLOCK: opening a FIFO without a writer must not wait for one.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return fail(std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) return fail(std::strerror(errno));
  if (S_ISDIR(st.st_mode)) return fail("is a directory");
  if (!S_ISREG(st.st_mode)) {
    return fail(std::string("not a regular file (") +
                (S_ISFIFO(st.st_mode)   ? "a FIFO"
                 : S_ISSOCK(st.st_mode) ? "a socket"
                                        : "a device") +
                "; give a file)");
  }
  if (st.st_size > max_bytes) {
    return fail("the file holds " + ByteCountText(st.st_size) +
                ", more than the " + ByteCountText(max_bytes) +
                " an input file may hold");
  }
  if (contents == nullptr) return true;
  contents->clear();
  contents->reserve(static_cast<size_t>(st.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail(std::strerror(errno));
    }
    if (n == 0) break;
    if (static_cast<std::int64_t>(contents->size()) + n > max_bytes) {
      return fail("the file grew beyond the " + ByteCountText(max_bytes) +
                  " an input file may hold");
    }
    contents->append(buffer, static_cast<size_t>(n));
  }
  return true;
}

}  // namespace handeye
