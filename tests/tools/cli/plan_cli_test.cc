// handeye plan, run as a user runs it: a plan from a candidate file and
// from sampled candidates, plan.yaml's fields read back, and the refusals
// of bad input (exit code 2, naming the file, the sample id or the flag).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/sim/synthetic_scene.h"
#include "io/formats/dataset_io.h"
#include "io/formats/plan_io.h"
#include "io/formats/sha256.h"
#include "tests/tools/cli/cli_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

class PlanCliTest : public testing::CliTest {
 protected:
  PlanCliTest() : CliTest("plan_cli") {}

  void SetUp() override {
    CliTest::SetUp();
    Dataset dataset;
    ASSERT_TRUE(Simulate(6, 3, &dataset));
    std::string error;
    ASSERT_TRUE(WriteDataset(dataset, Path("dataset.yaml"), &error)) << error;
  }

  static bool Simulate(int views, uint64_t seed, Dataset* dataset) {
    SceneOptions options;
    options.views = views;
    options.seed = seed;
    std::string error;
    return SynthesizeScene(options, dataset, nullptr, &error);
  }

  // A candidates file: the joints of `count` simulated views, ids c001...,
  // plus `extra` sample lines as written.
  void WriteCandidates(int count, const std::string& extra) const {
    Dataset pool;
    ASSERT_TRUE(Simulate(count, 9, &pool));
    std::ofstream out(Path("candidates.yaml"));
    out << "format: handeye-dataset/1\nsamples:\n";
    for (const Sample& s : pool.samples) {
      out << "  - id: \"c" << s.id << "\"\n    joints: [";
      for (size_t j = 0; j < s.joints->size(); ++j) {
        out << (j ? ", " : "") << (*s.joints)[j];
      }
      out << "]\n";
    }
    out << extra;
  }

  std::string Args(const std::string& more) const {
    return "plan --dataset=" + Path("dataset.yaml") + " --out=" +
           Path("out") + " " + more;
  }
};

TEST_F(PlanCliTest, PlansFromACandidateFileAndWritesPlanYaml) {
  // "far": 5 m away from everything, it cannot see the target.
  WriteCandidates(12,
                  "  - id: far\n    base_from_flange: {t: [5, 5, 5], "
                  "q_wxyz: [1, 0, 0, 0]}\n");
  const testing::RunResult r =
      Run(Args("--candidates=" + Path("candidates.yaml") + " --count=3"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("rot std deg"));
  EXPECT_THAT(r.out, HasSubstr("skipped \"far\""));

  PlanFile plan;
  std::string error;
  ASSERT_TRUE(ReadPlan(Path("out/plan.yaml"), &plan, nullptr, &error))
      << error;
  EXPECT_EQ(plan.dataset_path, Path("dataset.yaml"));
  std::string sha;
  ASSERT_TRUE(Sha256OfFile(Path("dataset.yaml"), &sha, &error));
  EXPECT_EQ(plan.dataset_sha256, sha);
  EXPECT_EQ(plan.criterion,
            "largest std, rotation / 0.1 deg plus translation / 1 mm");
  EXPECT_EQ(plan.candidates, Path("candidates.yaml"));
  EXPECT_EQ(plan.count, 3);
  ASSERT_EQ(plan.selected.size(), 3u);
  double previous = plan.current.max_translation_std_mm;
  EXPECT_GT(previous, 0.0);
  for (const PlanFileView& v : plan.selected) {
    EXPECT_THAT(v.id, HasSubstr("c0"));
    EXPECT_THAT(r.out, HasSubstr(v.id));
    EXPECT_TRUE(v.joints.has_value());
    EXPECT_EQ(v.corners, 54);  // the 9 x 6 board, all in view
    EXPECT_LT(v.sigmas.max_translation_std_mm, previous);
    previous = v.sigmas.max_translation_std_mm;
  }
  ASSERT_EQ(plan.skipped.size(), 1u);
  EXPECT_EQ(plan.skipped[0].id, "far");
  EXPECT_THAT(plan.skipped[0].reason, HasSubstr("would"));
  // Every field survives the round trip: written again, the same bytes.
  EXPECT_EQ(PlanToYaml(plan), testing::ReadAll(Path("out/plan.yaml")));
}

TEST_F(PlanCliTest, SamplesCandidatesWithoutAFile) {
  const testing::RunResult r =
      Run(Args("--samples=20 --count=2 --seed=4"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  PlanFile plan;
  std::string error;
  ASSERT_TRUE(ReadPlan(Path("out/plan.yaml"), &plan, nullptr, &error))
      << error;
  EXPECT_THAT(plan.candidates, HasSubstr("neighbourhood of the dataset"));
  ASSERT_FALSE(plan.notes.empty());
  EXPECT_THAT(plan.notes[0],
              HasSubstr("candidates: 20 from the neighbourhood"));
  ASSERT_EQ(plan.selected.size(), 2u);
  EXPECT_TRUE(plan.selected[0].base_from_flange.has_value());
  EXPECT_LT(plan.selected[1].sigmas.max_translation_std_mm,
            plan.current.max_translation_std_mm);
  // The same seed, the same plan.
  const std::string first = testing::ReadAll(Path("out/plan.yaml"));
  ASSERT_EQ(Run(Args("--samples=20 --count=2 --seed=4")).exit_code, 0);
  EXPECT_EQ(testing::ReadAll(Path("out/plan.yaml")), first);
}

TEST_F(PlanCliTest, ShorterPlanWithANote) {
  WriteCandidates(3, "");
  const testing::RunResult r =
      Run(Args("--candidates=" + Path("candidates.yaml") + " --count=10"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("note: asked for 10 views, only 3"));
  PlanFile plan;
  std::string error;
  ASSERT_TRUE(ReadPlan(Path("out/plan.yaml"), &plan, nullptr, &error));
  EXPECT_EQ(plan.selected.size(), 3u);
  ASSERT_EQ(plan.notes.size(), 1u);
}

TEST_F(PlanCliTest, RefusesBadInput) {
  const std::string candidates = "--candidates=" + Path("candidates.yaml");
  // A candidate without robot data.
  WriteCandidates(2, "  - id: c77\n");
  testing::RunResult r = Run(Args(candidates));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("candidates.yaml"));
  EXPECT_THAT(r.err, HasSubstr("sample \"c77\": no robot data"));
  // An id of the dataset.
  WriteCandidates(2, "  - id: \"002\"\n    joints: [0, 0, 0, 0, 0, 0]\n");
  r = Run(Args(candidates));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("sample \"002\": id already used by a view"));
  // Joints of the wrong length.
  WriteCandidates(2, "  - id: c78\n    joints: [0, 0]\n");
  r = Run(Args(candidates));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("\"c78\": key 'joints': expected 6 values"));
  // --count below 1.
  WriteCandidates(2, "");
  r = Run(Args(candidates + " --count=0"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("flag --count: must be at least 1"));
  // No --dataset.
  r = Run("plan --out=" + Path("out") + " " + candidates);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--dataset"));
  // A missing candidates file.
  r = Run(Args("--candidates=" + Path("nope.yaml")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("nope.yaml"));
  // Nothing was written by any of them.
  EXPECT_FALSE(std::filesystem::exists(Path("out/plan.yaml")));
  EXPECT_THAT(r.out, Not(HasSubstr("wrote")));
}

}  // namespace
}  // namespace handeye
