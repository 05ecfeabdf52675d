// Reading an input file within the stated bounds (core/limits.h): regular
// files only (a FIFO, socket or device would block or never end: refused
// without reading) and a size cap checked before any byte is read.
#ifndef HANDEYE_IO_FORMATS_INPUT_FILE_H_
#define HANDEYE_IO_FORMATS_INPUT_FILE_H_

#include <cstdint>
#include <string>

namespace handeye {

// Fails (false, *error = "<path>: cannot read: <why>") when `path` does not
// exist or cannot be opened, is a directory ("is a directory"), is not a
// regular file, or holds more than `max_bytes`. `contents` may be null: the
// checks alone, nothing read.
bool ReadInputFile(const std::string& path, std::int64_t max_bytes,
                   std::string* contents, std::string* error);

// "64 MiB", "2 GiB", "512 KiB", "100 bytes": a byte count for a message.
std::string ByteCountText(std::int64_t bytes);

}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_INPUT_FILE_H_
