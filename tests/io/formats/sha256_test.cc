#include "io/formats/sha256.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/io/io_test_util.h"

namespace handeye {
namespace {

// FIPS 180-2 / NIST CSRC example vectors.
TEST(Sha256, KnownVectors) {
  EXPECT_EQ(Sha256Hex(""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(
      Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
      "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(
      Sha256Hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmn"
                "hijklmnoijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu"),
      "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// Messages whose padding straddles a block boundary (55, 56, 63, 64 bytes).
TEST(Sha256, PaddingBoundaries) {
  EXPECT_EQ(Sha256Hex(std::string(55, 'a')),
            "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
  EXPECT_EQ(Sha256Hex(std::string(56, 'a')),
            "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
  EXPECT_EQ(Sha256Hex(std::string(64, 'a')),
            "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
}

TEST(Sha256, IncrementalEqualsOneShot) {
  std::string data;
  for (int i = 0; i < 1000; ++i) data.push_back(static_cast<char>(i * 7 + 3));
  for (size_t chunk : {1u, 3u, 63u, 64u, 65u, 999u}) {
    Sha256 sha;
    for (size_t at = 0; at < data.size(); at += chunk) {
      sha.Update(data.substr(at, chunk));
    }
    const auto digest = sha.Finish();
    std::string hex;
    for (uint8_t b : digest) {
      static const char kDigits[] = "0123456789abcdef";
      hex += kDigits[b >> 4];
      hex += kDigits[b & 0xf];
    }
    EXPECT_EQ(hex, Sha256Hex(data)) << "chunk " << chunk;
  }
}

TEST(Sha256, File) {
  testing::TempDir dir;
  const std::string path = dir.Write("data.bin", "abc");
  std::string hex, error;
  ASSERT_TRUE(Sha256OfFile(path, &hex, &error)) << error;
  EXPECT_EQ(hex, Sha256Hex("abc"));

  EXPECT_FALSE(Sha256OfFile(dir.File("missing.bin"), &hex, &error));
  EXPECT_EQ(
      error,
      dir.File("missing.bin") + ": cannot read: No such file or directory");
  EXPECT_FALSE(Sha256OfFile(dir.path(), &hex, &error));
  EXPECT_EQ(error, dir.path() + ": cannot read: is a directory");
}

}  // namespace
}  // namespace handeye
