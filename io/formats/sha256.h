// SHA-256 (FIPS 180-4), for the dataset fingerprint in result.yaml
// (`dataset: {path, sha256}`): a result can be traced to the exact bytes of
// the dataset file it was computed from. Computed by OpenSSL's libcrypto
// (linked privately; this header does not include OpenSSL).
#ifndef HANDEYE_IO_FORMATS_SHA256_H_
#define HANDEYE_IO_FORMATS_SHA256_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace handeye {

// Incremental hashing: Update() any number of times, then Finish() once.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void Update(const void* data, size_t size);
  void Update(const std::string& data) { Update(data.data(), data.size()); }
  // The 32-byte digest. The object must not be updated afterwards.
  std::array<uint8_t, 32> Finish();

 private:
  struct Context;  // OpenSSL's digest context.
  std::unique_ptr<Context> context_;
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
