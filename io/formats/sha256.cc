#include "io/formats/sha256.h"

#include <openssl/evp.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace handeye {
namespace {

std::string ToHex(const std::array<uint8_t, 32>& digest) {
  static const char kDigits[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(64);
  for (uint8_t byte : digest) {
    hex.push_back(kDigits[byte >> 4]);
    hex.push_back(kDigits[byte & 0xf]);
  }
  return hex;
}

// libcrypto fails only on allocation failure or a missing algorithm, neither
// of which the callers can act on.
void Check(int ok, const char* what) {
  if (ok != 1) throw std::runtime_error(std::string("sha256: ") + what);
}

}  // namespace

struct Sha256::Context {
  EVP_MD_CTX* ctx = nullptr;
  ~Context() { EVP_MD_CTX_free(ctx); }
};

Sha256::Sha256() : context_(std::make_unique<Context>()) {
  context_->ctx = EVP_MD_CTX_new();
  if (context_->ctx == nullptr) throw std::bad_alloc();
  Check(EVP_DigestInit_ex(context_->ctx, EVP_sha256(), nullptr),
        "EVP_DigestInit_ex failed");
}

Sha256::~Sha256() = default;

void Sha256::Update(const void* data, size_t size) {
  if (size == 0) return;
  Check(EVP_DigestUpdate(context_->ctx, data, size),
        "EVP_DigestUpdate failed");
}

std::array<uint8_t, 32> Sha256::Finish() {
  std::array<uint8_t, 32> digest{};
  unsigned int length = 0;
  Check(EVP_DigestFinal_ex(context_->ctx, digest.data(), &length),
        "EVP_DigestFinal_ex failed");
  if (length != digest.size()) Check(0, "unexpected digest length");
  return digest;
}

std::string Sha256Hex(const std::string& data) {
  std::array<uint8_t, 32> digest{};
  unsigned int length = 0;
  Check(EVP_Digest(data.data(), data.size(), digest.data(), &length,
                   EVP_sha256(), nullptr),
        "EVP_Digest failed");
  if (length != digest.size()) Check(0, "unexpected digest length");
  return ToHex(digest);
}

bool Sha256OfFile(const std::string& path,
                  std::string* hex,
                  std::string* error) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    if (error != nullptr) *error = path + ": cannot read: is a directory";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (error != nullptr) {
      *error = path + ": cannot read: " + std::strerror(errno);
    }
    return false;
  }
  Sha256 sha;
  std::vector<char> chunk(1 << 16);
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    if (in.gcount() > 0)
      sha.Update(chunk.data(), static_cast<size_t>(in.gcount()));
  }
  if (in.bad()) {
    if (error != nullptr) *error = path + ": read error";
    return false;
  }
  *hex = ToHex(sha.Finish());
  return true;
}

}  // namespace handeye
