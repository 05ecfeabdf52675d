#include "io/formats/sha256.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/io/io_test_util.h"

namespace handeye {
namespace {

// FIPS 180-2 appendix B and NIST CSRC example vectors (one block, two
// blocks, 896 bits, one million "a").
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

// The FIPS 180 two-block message fed in chunks that split it at every kind of
// place (inside a word, at and around the 64-byte block boundary): the digest
// must still be the standard's.
TEST(Sha256, IncrementalMatchesStandard) {
  const std::string message =
      "abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmn"
      "hijklmnoijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu";
  const std::string expected =
      "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1";
  for (size_t chunk : {1u, 3u, 55u, 56u, 63u, 64u, 65u, 111u}) {
    Sha256 sha;
    for (size_t at = 0; at < message.size(); at += chunk) {
      sha.Update(message.substr(at, chunk));
    }
    const auto digest = sha.Finish();
    std::string hex;
    for (uint8_t b : digest) {
      static const char kDigits[] = "0123456789abcdef";
      hex += kDigits[b >> 4];
      hex += kDigits[b & 0xf];
    }
    EXPECT_EQ(hex, expected) << "chunk " << chunk;
  }
}

TEST(Sha256, File) {
  testing::TempDir dir;
  const std::string path = dir.Write("data.bin", "abc");
  std::string hex, error;
  ASSERT_TRUE(Sha256OfFile(path, &hex, &error)) << error;
  EXPECT_EQ(hex,
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");

  EXPECT_FALSE(Sha256OfFile(dir.File("missing.bin"), &hex, &error));
  EXPECT_EQ(
      error,
      dir.File("missing.bin") + ": cannot read: No such file or directory");
  EXPECT_FALSE(Sha256OfFile(dir.path(), &hex, &error));
  EXPECT_EQ(error, dir.path() + ": cannot read: is a directory");
}

}  // namespace
}  // namespace handeye
