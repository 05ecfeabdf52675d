#include "refine/internal/identifiability.h"

#include <ceres/ceres.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace handeye {
namespace {

using ::testing::HasSubstr;

// r_i = x_i * (a + 2 b) + c * z_i - y_i: a and b only appear as a + 2b.
struct ToyCost {
  ToyCost(double x, double z) : x(x), z(z) {}
  template <typename T>
  bool operator()(const T* ab, const T* c, T* r) const {
    r[0] = T(x) * (ab[0] + T(2.0) * ab[1]) + c[0] * T(z) - T(1.0);
    return true;
  }
  double x, z;
};

LabeledBlock Block(const std::string& name, double* values,
                   std::vector<std::string> coordinates) {
  LabeledBlock b;
  b.block_name = name;
  b.values_ptr = values;
  for (const std::string& c : coordinates) {
    b.names.push_back(name + "." + c);
    b.units.push_back("");
    b.to_human.push_back(1.0);
    b.values.push_back(0.0);
    b.free.push_back(true);
  }
  return b;
}

TEST(IdentifiabilityTest, FindsTheDependentColumnAndItsPartner) {
  double ab[2] = {0.1, 0.2}, c = 0.3;
  ceres::Problem problem;
  for (int i = 0; i < 10; ++i) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<ToyCost, 1, 2, 1>(
            new ToyCost(1.0 + i, 0.5 * i * i)),
        nullptr, ab, &c);
  }
  std::vector<UnidentifiableParameter> out;
  std::string error;
  ASSERT_TRUE(FindUnidentifiableParameters(
      &problem, {Block("pose", &c, {"z"}), Block("robot", ab, {"a", "b"})},
      IdentifiabilityOptions(), &out, &error));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].name, "robot.b");  // the later of the pair is fixed
  EXPECT_EQ(out[0].block, 1);
  EXPECT_EQ(out[0].coordinate, 1);
  EXPECT_NEAR(out[0].correlation, 1.0, 1e-9);
  EXPECT_THAT(out[0].reason, HasSubstr("trades against robot (a)"));
  EXPECT_THAT(out[0].reason, HasSubstr("correlation 1.000"));
}

TEST(IdentifiabilityTest, SeparableParametersAreKept) {
  double ab[2] = {0.1, 0.2}, c = 0.3;
  ceres::Problem problem;
  for (int i = 0; i < 10; ++i) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<ToyCost, 1, 2, 1>(
            new ToyCost(1.0 + i, 0.5 * i * i)),
        nullptr, ab, &c);
  }
  problem.SetManifold(ab, new ceres::SubsetManifold(2, {1}));
  LabeledBlock robot = Block("robot", ab, {"a", "b"});
  robot.free[1] = false;
  std::vector<UnidentifiableParameter> out;
  std::string error;
  ASSERT_TRUE(FindUnidentifiableParameters(
      &problem, {Block("pose", &c, {"z"}), robot}, IdentifiabilityOptions(),
      &out, &error));
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace handeye
