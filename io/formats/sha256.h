// SHA-256 (FIPS 180-4), for the dataset fingerprint in result.yaml
// (`dataset: {path, sha256}`): a result can be traced to the exact bytes of
// the dataset file it was computed from.
#ifndef HANDEYE_IO_FORMATS_SHA256_H_
#define HANDEYE_IO_FORMATS_SHA256_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace handeye {

// Incremental hashing: Update() any number of times, then Finish() once.
class Sha256 {
 public:
  Sha256();
  void Update(const void* data, size_t size);
  void Update(const std::string& data) { Update(data.data(), data.size()); }
  // The 32-byte digest. The object must not be updated afterwards.
  std::array<uint8_t, 32> Finish();

 private:
  void ProcessBlock(const uint8_t* block);

  std::array<uint32_t, 8> state_;
  std::array<uint8_t, 64> buffer_;
  size_t buffer_size_ = 0;
  uint64_t total_bytes_ = 0;
};

// Lower-case hexadecimal digest of `data` (64 characters).
std::string Sha256Hex(const std::string& data);

// Digest of the file's bytes. Returns false with *error naming the file when
// it cannot be read.
bool Sha256OfFile(const std::string& path,
                  std::string* hex,
                  std::string* error);

}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_SHA256_H_
