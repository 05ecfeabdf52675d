#include "io/formats/atomic_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <string>

#include "tests/io/io_test_util.h"

namespace handeye {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::UnorderedElementsAre;

TEST(AtomicFile, WritesNewFile) {
  testing::TempDir dir;
  const std::string path = dir.File("result.yaml");
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(path, "format: x\n", &error)) << error;
  EXPECT_EQ(testing::ReadFileText(path), "format: x\n");
  EXPECT_THAT(dir.List(), ElementsAre("result.yaml"));  // no temporary left
}

TEST(AtomicFile, ReplacesExistingFileAndKeepsItsMode) {
  testing::TempDir dir;
  const std::string path = dir.Write("result.yaml", "old contents, longer\n");
  ASSERT_EQ(::chmod(path.c_str(), 0640), 0);
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(path, "new\n", &error)) << error;
  EXPECT_EQ(testing::ReadFileText(path), "new\n");
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  EXPECT_THAT(dir.List(), ElementsAre("result.yaml"));
}

TEST(AtomicFile, EmptyContents) {
  testing::TempDir dir;
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(dir.File("empty"), "", &error)) << error;
  EXPECT_EQ(testing::ReadFileText(dir.File("empty")), "");
}

TEST(AtomicFile, MissingDirectoryFailsCleanly) {
  testing::TempDir dir;
  const std::string path = dir.File("no/such/dir/result.yaml");
  std::string error;
  EXPECT_FALSE(WriteFileAtomically(path, "x", &error));
  EXPECT_EQ(error,
            "cannot write '" + path + "': cannot create a temporary file in '" +
                dir.File("no/such/dir") + "': No such file or directory");
  EXPECT_TRUE(dir.List().empty());
}

TEST(AtomicFile, PathIsADirectory) {
  testing::TempDir dir;
  dir.Write("out/keep.txt", "keep");
  std::string error;
  EXPECT_FALSE(WriteFileAtomically(dir.File("out"), "x", &error));
  EXPECT_EQ(
      error,
      "cannot write '" + dir.File("out") + "': is a directory: Is a directory");
  EXPECT_EQ(testing::ReadFileText(dir.File("out/keep.txt")), "keep");
  EXPECT_THAT(dir.List(), ElementsAre("out"));
}

// Whatever step fails, the old file is intact and no temporary remains.
TEST(AtomicFile, FailureAtEveryStepLeavesExistingFileUntouched) {
  using internal::AtomicWriteFault;
  testing::TempDir dir;
  const std::string path = dir.Write("result.yaml", "the old result\n");
  dir.Write("other.txt", "unrelated");
  for (AtomicWriteFault fault : {AtomicWriteFault::kCreate,
                                 AtomicWriteFault::kWrite,
                                 AtomicWriteFault::kFsync,
                                 AtomicWriteFault::kRename}) {
    std::string error;
    EXPECT_FALSE(internal::WriteFileAtomicallyWithFault(
        path, "a new, different result\n", fault, &error));
    EXPECT_THAT(error, HasSubstr("cannot write '" + path + "'"));
    EXPECT_EQ(testing::ReadFileText(path), "the old result\n");
    EXPECT_THAT(dir.List(), UnorderedElementsAre("result.yaml", "other.txt"));
  }
}

TEST(AtomicFile, FailureLeavesNoFileWhenNoneExisted) {
  using internal::AtomicWriteFault;
  testing::TempDir dir;
  for (AtomicWriteFault fault : {AtomicWriteFault::kWrite,
                                 AtomicWriteFault::kFsync,
                                 AtomicWriteFault::kRename}) {
    std::string error;
    EXPECT_FALSE(internal::WriteFileAtomicallyWithFault(
        dir.File("result.yaml"), "x", fault, &error));
    EXPECT_TRUE(dir.List().empty());
  }
}

}  // namespace
}  // namespace handeye
