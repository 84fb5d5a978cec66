// ribo-worker eval and fold, run as a person runs them: real binary, arguments, exit codes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "ribo/v1/ribo.pb.h"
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

// The nodes of a fixed-length ribbon CPPN in text format, with `ud`'s and `lr`'s activations.
std::string RibbonNodes(const std::string& ud = "BIPOLAR_SIGMOID",
                        const std::string& lr = "BIPOLAR_SIGMOID") {
  return "nodes { id: 0 kind: INPUT } nodes { id: 1 kind: INPUT } nodes { id: 2 kind: BIAS }\n"
         "nodes { id: 3 kind: OUTPUT activation: " +
         ud + " }\nnodes { id: 4 kind: OUTPUT activation: " + lr + " }\n";
}

// Runs `ribo-worker eval FILE` and checks the failure: exit code 2 and one line naming `what`.
void ExpectBadGenome(const std::string& file, const std::string& what) {
  const auto run = RunProcess({kWorker, "eval", file, "--steps", "10"});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_EQ(CountLines(run.err), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr(what));
  EXPECT_EQ(run.out, "");
}

TEST(WorkerCli, BadGenesAreNamedInOneLineWithExitCodeTwo) {
  testing::TempDir dir;
  ExpectBadGenome(
      dir.Write("dangling.txtpb", RibbonNodes() + "connections { innovation: 6 from_node: 9 "
                                                  "to_node: 3 weight: 1 }\n"),
      "dangling.txtpb: genome 0: connection gene 6 (9 -> 3) refers to node 9");
  ExpectBadGenome(
      dir.Write(
          "nan.txtpb",
          RibbonNodes() + "connections { innovation: 7 from_node: 1 to_node: 4 weight: nan }\n"),
      "nan.txtpb: genome 0: connection gene 7 (1 -> 4) has a non-finite weight");
  ExpectBadGenome(dir.Write("sigmoid.txtpb", "id: 3\n" + RibbonNodes("BIPOLAR_SIGMOID", "SIGMOID")),
                  "sigmoid.txtpb: genome 3: node gene 4 (output lr) has activation SIGMOID; "
                  "outputs use BIPOLAR_SIGMOID");
}

TEST(WorkerCli, GenomeFileInJson) {
  testing::TempDir dir;
  const std::string nodes =
      R"({"id": 5, "nodes": [{"id": 0, "kind": "INPUT"}, {"id": 1, "kind": "INPUT"},)"
      R"( {"id": 2, "kind": "BIAS"}, {"id": 3, "kind": "OUTPUT", "activation": "BIPOLAR_SIGMOID"},)"
      R"( {"id": 4, "kind": "OUTPUT", "activation": "BIPOLAR_SIGMOID"}],)";
  const std::string good = dir.Write(
      "good.json", nodes + R"( "connections": [{"fromNode": 2, "toNode": 4, "weight": 1}]})");
  const auto run =
      RunProcess({kWorker, "eval", good, "--segments", "30", "--spacing", "10", "--steps", "20"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr(R"("fold_pattern":".LLLLLLLLL.LLLLLLLLL.LLLLLLLLL")"));
  ExpectBadGenome(
      dir.Write("dangling.json", nodes + R"( "connections": [{"innovation": 2, "fromNode": 9,)"
                                         R"( "toNode": 3, "weight": 0.5}]})"),
      "dangling.json: genome 5: connection gene 2 (9 -> 3) refers to node 9");
}

TEST(WorkerCli, OutputSigmoidSlopeIsAnOption) {
  testing::TempDir dir;
  // bias -> ud with weight 0.1: ud = 0.240 at the default slope 4.9, 0.462 at slope 10.
  const std::string genome =
      dir.Write("weak.txtpb", RibbonNodes() +
                                  "connections { innovation: 0 from_node: 2 to_node: 3 "
                                  "weight: 0.1 }\n");
  const std::vector<std::string> args = {kWorker,   "eval",      genome, "--segments",
                                         "30",      "--spacing", "10",   "--no-collisions",
                                         "--steps", "10"};
  const auto plain = RunProcess(args);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_THAT(plain.out, HasSubstr(R"("fold_pattern":"..............................")"));
  std::vector<std::string> steep = args;
  steep.insert(steep.end(), {"--output-sigmoid-slope", "10"});
  const auto run = RunProcess(steep);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr(R"("fold_pattern":".UUUUUUUUU.UUUUUUUUU.UUUUUUUUU")"));
}

TEST(WorkerCli, RibbonAboveTheLengthLimitFailsAtOnce) {
  testing::TempDir dir;
  const std::string genome = dir.Write("seed.txtpb", RibbonNodes());
  for (const char* command : {"eval", "fold"}) {
    // 4294967280 is a multiple of 10: without the limit, an allocation of ~4e9 segments.
    const auto run =
        RunProcess({kWorker, command, genome, "--segments", "4294967280", "--spacing", "10"},
                   std::chrono::seconds(20));
    EXPECT_FALSE(run.timed_out) << command;
    EXPECT_EQ(run.exit_code, 2) << command << ": " << run.err;
    EXPECT_EQ(CountLines(run.err), 1) << run.err;
    EXPECT_THAT(run.err, HasSubstr("ribbon.segments 4294967280 exceeds the limit of 10000"));
  }
}

// Self-avoiding folding gives way where the design as the CPPN made it collides, and says where.
TEST(WorkerCli, SelfAvoidingFoldingSaysWhereItFellBack) {
  const std::string genome = std::string(RIBO_SOURCE_DIR) + "/deploy/examples/symmetric-legs.txtpb";
  const auto designed =
      RunProcess({kWorker, "fold", genome, "--segments", "150", "--spacing", "10"});
  const auto avoiding = RunProcess({kWorker, "fold", genome, "--segments", "150", "--spacing", "10",
                                    "--folding", "self-avoiding"});
  ASSERT_EQ(designed.exit_code, 0) << designed.err;
  ASSERT_EQ(avoiding.exit_code, 0) << avoiding.err;
  EXPECT_THAT(designed.out, HasSubstr("\"fold_collision\":true"));
  EXPECT_THAT(designed.out, ::testing::Not(HasSubstr("\"fallback\"")));
  EXPECT_THAT(avoiding.out, HasSubstr("\"fallback\":[{\"position\":"));
  EXPECT_NE(designed.out.substr(0, 170), avoiding.out.substr(0, 170));  // The patterns differ.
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

TEST(WorkerCli, VersionNamesTheReleaseTheProtocolAndTheModelOfBothPrograms) {
  for (const std::string& program :
       {std::string("worker/ribo-worker"), std::string("master/ribo-master")}) {
    const std::string path = testing::BinaryPath(program);
    if (!std::filesystem::exists(path)) continue;  // No master in a worker-only build.
    const auto run = RunProcess({path, "--version"});
    EXPECT_EQ(run.exit_code, 0) << program << ": " << run.err;
    const std::string name = program.substr(program.find('/') + 1);
    EXPECT_EQ(run.out, name + " " RIBO_PROJECT_VERSION " (protocol 1, model " +
                           std::to_string(::ribo::v1::MODEL_VERSION_CURRENT) + ")\n");
  }
}

}  // namespace
}  // namespace ribo
