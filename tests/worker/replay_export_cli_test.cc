// ribo-worker replay and export, run as a person runs them: real binary, files, exit codes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/proto/message_io.h"
#include "ribo/v1/ribo.pb.h"
#include "tests/common/test_patterns.h"
#include "tests/support/subprocess.h"
#include "tests/worker/mesh_check.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using ::testing::HasSubstr;
using testing::RunProcess;

const std::string kWorker = testing::BinaryPath("worker/ribo-worker");
const std::string kWalker =
    testing::PatternWith(60, {{3, 'U'}, {7, 'D'}, {15, 'L'}, {25, 'U'}, {33, 'R'}, {45, 'D'}});

template <class Message>
Message Parse(const std::string& json) {
  Message message;
  const Status parsed = ParseMessage(json, "output", &message);
  EXPECT_TRUE(parsed.ok()) << parsed.error();
  return message;
}

int CountLines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST(ReplayCli, ResultIsWhatEvalPrints) {
  for (const std::string engine : {"FAST", "REFERENCE"}) {
    const std::vector<std::string> robot = {"--folds", kWalker, "--spacing", "10",
                                            "--steps", "150",   "--engine",  engine};
    std::vector<std::string> eval_args = {kWorker, "eval"};
    std::vector<std::string> replay_args = {kWorker, "replay", "--every", "50"};
    eval_args.insert(eval_args.end(), robot.begin(), robot.end());
    replay_args.insert(replay_args.end(), robot.begin(), robot.end());
    const auto eval = RunProcess(eval_args);
    const auto replay = RunProcess(replay_args);
    ASSERT_EQ(eval.exit_code, 0) << eval.err;
    ASSERT_EQ(replay.exit_code, 0) << replay.err;
    EXPECT_EQ(CountLines(replay.out), 1);
    pb::EvaluationResult evaluated = Parse<pb::EvaluationResult>(eval.out);
    pb::Trajectory trajectory = Parse<pb::Trajectory>(replay.out);
    ASSERT_EQ(evaluated.status(), pb::OK) << engine;
    EXPECT_EQ(trajectory.result().fitness(), evaluated.fitness()) << engine;  // Bit for bit.
    evaluated.clear_compute_time_s();
    trajectory.mutable_result()->clear_compute_time_s();
    EXPECT_EQ(trajectory.result().SerializeAsString(), evaluated.SerializeAsString()) << engine;
    ASSERT_EQ(trajectory.frames_size(), 4);  // Steps 0, 50, 100, 150.
    EXPECT_EQ(trajectory.frames(3).step(), 150U);
    EXPECT_EQ(trajectory.bodies_size(), 6);
    EXPECT_EQ(trajectory.motors_size(), 5);
  }
}

TEST(ReplayCli, WritesTheFileWithTheSchemasFieldNames) {
  testing::TempDir dir;
  const std::string out = dir.path() + "/walk.json";
  const auto run = RunProcess(
      {kWorker, "replay", "--folds", kWalker, "--spacing", "10", "--steps", "12", "--out", out});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, "");
  const std::string json = testing::ReadWholeFile(out);
  for (const char* field :
       {R"("result":{)", R"("bodies":[{"boxes":[{"center":[)", R"("rotation":[)", R"("size":[)",
        R"("first_segment":0,"last_segment":2})", R"("motors":[{"first_body":0,"second_body":1,)",
        R"("first_anchor":[)", R"("second_anchor":[)", R"("axis":[)",
        R"("frames":[{"step":0,"poses":[)", R"("every_steps":5)", R"("time_step_s":0.01)"}) {
    EXPECT_THAT(json, HasSubstr(field));
  }
  const pb::Trajectory trajectory = Parse<pb::Trajectory>(json);
  std::vector<std::uint32_t> steps;
  for (const auto& frame : trajectory.frames()) steps.push_back(frame.step());
  EXPECT_THAT(steps, ::testing::ElementsAre(0, 5, 10, 12));
}

TEST(ReplayCli, FoldCollisionGivesTheResultAndTheStartPose) {
  const auto run =
      RunProcess({kWorker, "replay", "--folds", testing::CrossingPattern(), "--spacing", "10"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const pb::Trajectory trajectory = Parse<pb::Trajectory>(run.out);
  EXPECT_EQ(trajectory.result().status(), pb::FOLD_COLLISION);
  EXPECT_EQ(trajectory.result().fold_collision().second_segment(), 23U);
  EXPECT_EQ(trajectory.bodies_size(), 6);
  ASSERT_EQ(trajectory.frames_size(), 1);
  EXPECT_EQ(trajectory.frames(0).poses_size(), 42);
}

void ExpectBadInput(const std::vector<std::string>& args, const std::string& message) {
  const auto run = RunProcess(args);
  EXPECT_EQ(run.exit_code, 2) << args[1] << " " << message << ": " << run.err;
  EXPECT_EQ(CountLines(run.err), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr(message));
}

TEST(ReplayCli, BadInputIsOneLineAndExitTwo) {
  testing::TempDir dir;
  const std::string dots(60, '.');
  ExpectBadInput({kWorker, "replay", "--folds", "..........L.........", "--spacing", "10"},
                 "--folds #1: fold pattern position 10");
  ExpectBadInput({kWorker, "replay", "--folds", dots, "--folds", dots}, "one robot at a time");
  ExpectBadInput({kWorker, "replay"}, "nothing to evaluate");
  ExpectBadInput({kWorker, "replay", "--folds", dots, "--erp", "x"}, "--erp x");
  ExpectBadInput({kWorker, "replay", "--folds", dots, "--out", dir.path() + "/no/such/dir.json"},
                 "cannot write");
  const auto zero = RunProcess({kWorker, "replay", "--folds", dots, "--every", "0"});
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_THAT(zero.err, HasSubstr("--every"));
}

// The mesh file read back: one closed outward shell per box, and the volume of the segments.
double CheckMesh(const std::string& format, const std::string& bytes, std::size_t* shells) {
  std::vector<testing::MeshShell> parsed;
  if (format == "stl") {
    std::string header;
    std::vector<testing::MeshTriangle> triangles;
    EXPECT_EQ(testing::ParseBinaryStl(bytes, &header, &triangles), std::nullopt);
    EXPECT_THAT(header, ::testing::StartsWith("ribo folded robot, 60 segments"));
    EXPECT_EQ(testing::CheckFacetNormals(triangles), std::nullopt);
    parsed = testing::SplitShells(triangles, 12);
  } else {
    EXPECT_EQ(testing::ParseObj(bytes, &parsed), std::nullopt);
  }
  double volume = 0;
  for (std::size_t s = 0; s < parsed.size(); ++s) {
    EXPECT_EQ(parsed[s].size(), 12U);
    EXPECT_EQ(testing::CheckClosedOutward(parsed[s]), std::nullopt) << format << " shell " << s;
    volume += testing::SignedVolume(parsed[s]);
  }
  *shells = parsed.size();
  return volume;
}

TEST(ExportCli, BothFormatsInBothUnitsAreClosedMeshesOfTheRobot) {
  testing::TempDir dir;
  const double segment_volume = 0.5 * 0.4 * 0.1;  // The schema's default segment. m^3.
  for (const std::string format : {"stl", "obj"}) {
    for (const std::string units : {"m", "mm"}) {
      const std::string out = dir.path() + "/robot-" + units + "." + format;
      const auto run = RunProcess({kWorker, "export", "--folds", kWalker, "--spacing", "10",
                                   "--format", format, "--units", units, "--out", out});
      ASSERT_EQ(run.exit_code, 0) << run.err;
      std::size_t shells = 0;
      const double volume = CheckMesh(format, testing::ReadWholeFile(out), &shells);
      const double scale = units == "mm" ? 1e9 : 1.0;
      EXPECT_NEAR(volume / scale, 60 * segment_volume, 1e-5) << format << " " << units;
      // Straight runs merged: one shell per run, fewer than the 60 segments.
      EXPECT_EQ(shells, 12U) << format << " " << units;
    }
  }
  const std::string out = dir.path() + "/per-segment.stl";
  const auto run = RunProcess({kWorker, "export", "--folds", kWalker, "--spacing", "10", "--format",
                               "stl", "--per-segment", "--out", out});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::size_t shells = 0;
  (void)CheckMesh("stl", testing::ReadWholeFile(out), &shells);
  EXPECT_EQ(shells, 60U);
}

TEST(ExportCli, OnTerrainTheRobotStandsOnItsClosedBlocks) {
  testing::TempDir dir;
  const std::string out = dir.path() + "/stairs.obj";
  const auto run = RunProcess({kWorker, "export", "--folds", kWalker, "--spacing", "10", "--format",
                               "obj", "--terrain", "STEPS", "--out", out});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string obj = testing::ReadWholeFile(out);
  std::vector<testing::MeshShell> shells;
  ASSERT_EQ(testing::ParseObj(obj, &shells), std::nullopt);
  ASSERT_GT(shells.size(), 12U);  // The robot's 12 boxes, then the steps.
  double lowest = INFINITY;
  for (std::size_t s = 0; s < shells.size(); ++s) {
    EXPECT_EQ(testing::CheckClosedOutward(shells[s]), std::nullopt) << "shell " << s;
    if (s >= 12) continue;
    for (const auto& t : shells[s]) {
      for (const auto& v : t.v) lowest = std::min(lowest, v.z());
    }
  }
  EXPECT_THAT(obj, HasSubstr("\no terrain12\n"));
  EXPECT_GE(lowest, 0.01 - 1e-9);  // Dropped from 1 cm above the ground or a step.
}

TEST(ExportCli, BadInputIsOneLineAndExitTwo) {
  testing::TempDir dir;
  const std::string dots(60, '.');
  const std::string out = dir.path() + "/robot.stl";
  ExpectBadInput({kWorker, "export", "--folds", dots, "--format", "ply", "--out", out},
                 "--format ply: expected stl, obj, bend or gcode");
  ExpectBadInput(
      {kWorker, "export", "--folds", dots, "--format", "stl", "--units", "cm", "--out", out},
      "--units cm: expected m or mm");
  ExpectBadInput({kWorker, "export", "--folds", "..........L.........", "--spacing", "10",
                  "--format", "obj", "--out", out},
                 "--folds #1: fold pattern position 10");
  ExpectBadInput({kWorker, "export", "--folds", dots, "--format", "stl", "--out",
                  dir.path() + "/no/such/dir.stl"},
                 "cannot write");
  const auto missing = RunProcess({kWorker, "export", "--folds", dots, "--format", "stl"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("--out"));
}

}  // namespace
}  // namespace ribo
