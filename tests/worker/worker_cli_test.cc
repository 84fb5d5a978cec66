// ribo-worker eval and fold, run as a person runs them: real binary, arguments, exit codes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>

#include "tests/common/test_patterns.h"
#include "tests/support/subprocess.h"

namespace ribo {
namespace {

using ::testing::HasSubstr;
using testing::RunProcess;

const std::string kWorker = testing::BinaryPath("worker/ribo-worker");

std::string WithoutComputeTime(const std::string& json) {
  return std::regex_replace(json, std::regex(R"("compute_time_s":[0-9.e-]+)"), "");
}

int CountLines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST(WorkerCli, EvalPrintsOneJsonObjectPerRobot) {
  const auto run = RunProcess({kWorker, "eval", "--folds", std::string(60, '.'), "--folds",
                               testing::CrossingPattern(), "--spacing", "10", "--steps", "100"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(CountLines(run.out), 2);
  EXPECT_THAT(run.out, HasSubstr(R"("status":"OK")"));
  EXPECT_THAT(run.out, HasSubstr(R"("status":"FOLD_COLLISION")"));
  EXPECT_THAT(run.out, HasSubstr(R"("steps_simulated":100)"));
}

TEST(WorkerCli, TwoProcessesGiveTheSameResultBitForBit) {
  const std::vector<std::string> args = {
      kWorker, "eval", "--folds", testing::CrossingPattern(), "--spacing", "10", "--no-collisions"};
  const auto a = RunProcess(args);
  const auto b = RunProcess(args);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_THAT(a.out, HasSubstr(R"("fitness":)"));
  EXPECT_EQ(WithoutComputeTime(a.out), WithoutComputeTime(b.out));
}

TEST(WorkerCli, GenomeFileInTextFormat) {
  testing::TempDir dir;
  const std::string genome = dir.Write("seed.txtpb", R"(
    nodes { id: 0 kind: INPUT }  nodes { id: 1 kind: INPUT }  nodes { id: 2 kind: BIAS }
    nodes { id: 3 kind: OUTPUT activation: BIPOLAR_SIGMOID }
    nodes { id: 4 kind: OUTPUT activation: BIPOLAR_SIGMOID }
    connections { innovation: 0 from_node: 2 to_node: 3 weight: 1 }
  )");
  const auto run =
      RunProcess({kWorker, "eval", genome, "--segments", "30", "--spacing", "10", "--steps", "20"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr(R"("fold_pattern":".UUUUUUUUU.UUUUUUUUU.UUUUUUUUU")"));
}

TEST(WorkerCli, BadInputIsOneLineAndNonZeroExit) {
  testing::TempDir dir;
  const auto boundary =
      RunProcess({kWorker, "eval", "--folds", "..........L.........", "--spacing", "10"});
  EXPECT_NE(boundary.exit_code, 0);
  EXPECT_EQ(CountLines(boundary.err), 1) << boundary.err;
  EXPECT_THAT(boundary.err, HasSubstr("position 10"));

  const std::string typo =
      dir.Write("typo.txtpb", "nodes { id: 0 kind: INPUT }\nnodez { id: 1 }\n");
  const auto parse = RunProcess({kWorker, "eval", typo});
  EXPECT_NE(parse.exit_code, 0);
  EXPECT_EQ(CountLines(parse.err), 1) << parse.err;
  EXPECT_THAT(parse.err, HasSubstr("typo.txtpb:2:"));

  const std::string cyclic = dir.Write("cyclic.txtpb", R"(
    nodes { id: 0 kind: INPUT } nodes { id: 1 kind: INPUT } nodes { id: 2 kind: BIAS }
    nodes { id: 3 kind: OUTPUT activation: BIPOLAR_SIGMOID }
    nodes { id: 4 kind: OUTPUT activation: BIPOLAR_SIGMOID }
    nodes { id: 5 kind: HIDDEN activation: SIN }
    connections { innovation: 1 from_node: 3 to_node: 5 weight: 1 }
    connections { innovation: 2 from_node: 5 to_node: 3 weight: 1 }
  )");
  const auto cycle = RunProcess({kWorker, "eval", cyclic});
  EXPECT_NE(cycle.exit_code, 0);
  EXPECT_THAT(cycle.err, HasSubstr("closes a cycle"));

  const auto number = RunProcess({kWorker, "eval", "--folds", std::string(60, '.'), "--erp", "x"});
  EXPECT_NE(number.exit_code, 0);
  EXPECT_THAT(number.err, HasSubstr("--erp x"));

  const auto missing = RunProcess({kWorker, "eval", dir.path() + "/absent.txtpb"});
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_THAT(missing.err, HasSubstr("absent.txtpb: cannot open file"));
}

TEST(WorkerCli, FoldPrintsGeometryAndTheFirstOffendingPair) {
  const auto run =
      RunProcess({kWorker, "fold", "--folds", testing::CrossingPattern(), "--spacing", "10"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(CountLines(run.out), 1);
  EXPECT_THAT(run.out, HasSubstr(R"("fold_collision":true)"));
  EXPECT_THAT(
      run.out,
      HasSubstr(
          R"("first_collision":{"first_segment":2,"second_segment":23,"first_part":0,"second_part":2})"));
  EXPECT_THAT(run.out, HasSubstr(R"("motor":[{"index":0,"boundary":10,)"));
  // 60 segments, each with its centre and three axes.
  const std::regex center(R"("center":)");
  EXPECT_EQ(std::distance(std::sregex_iterator(run.out.begin(), run.out.end(), center),
                          std::sregex_iterator()),
            60);
}

}  // namespace
}  // namespace ribo
