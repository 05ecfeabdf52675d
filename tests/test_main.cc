// The one gtest main of the project: every test starts from the same seed, so
// no test depends on the order the tests run in.
#include <glog/logging.h>
#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace {
class SeedEveryTest : public testing::EmptyTestEventListener {
  void OnTestStart(const testing::TestInfo& /*info*/) override {
    handeye::testing::Rng().seed(handeye::testing::kTestSeed);
  }
};
}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = 1;
  testing::UnitTest::GetInstance()->listeners().Append(new SeedEveryTest);
  return RUN_ALL_TESTS();
}
