// ribo-worker replay and export, run as a person runs them: real binary, files, exit codes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <sstream>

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

// What ffprobe says of a video: "width=..", "height=..", "nb_read_frames=..", "duration=..".
std::map<std::string, std::string> Probe(const std::string& file) {
  const auto probe =
      RunProcess({"/usr/bin/ffprobe", "-v", "error", "-count_frames", "-show_entries",
                  "stream=width,height,nb_read_frames:format=duration,format_name", "-of",
                  "default=nw=1", file});
  EXPECT_EQ(probe.exit_code, 0) << probe.err;
  std::map<std::string, std::string> fields;
  std::istringstream lines(probe.out);
  for (std::string line; std::getline(lines, line);) {
    const auto equals = line.find('=');
    if (equals != std::string::npos) fields[line.substr(0, equals)] = line.substr(equals + 1);
  }
  return fields;
}

// Every frame of a video as 8-bit RGB, decoded by ffmpeg.
std::vector<std::string> Frames(const std::string& file, int width, int height) {
  const auto decoded = RunProcess(
      {"/usr/bin/ffmpeg", "-v", "error", "-i", file, "-f", "rawvideo", "-pix_fmt", "rgb24", "-"});
  EXPECT_EQ(decoded.exit_code, 0) << decoded.err;
  const std::size_t size = 3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  std::vector<std::string> frames;
  for (std::size_t at = 0; at + size <= decoded.out.size(); at += size)
    frames.push_back(decoded.out.substr(at, size));
  return frames;
}

// Pixels where two frames differ by more than a video encoder's noise.
int Changed(const std::string& a, const std::string& b) {
  int changed = 0;
  for (std::size_t i = 0; i + 2 < a.size() && i + 2 < b.size(); i += 3) {
    int most = 0;
    for (std::size_t c = 0; c < 3; ++c) {
      most = std::max(most, std::abs(static_cast<unsigned char>(a[i + c]) -
                                     static_cast<unsigned char>(b[i + c])));
    }
    changed += most > 48;
  }
  return changed;
}

TEST(ReplayVideo, AnMp4HasTheSizeFramesAndDurationAsked) {
  testing::TempDir dir;
  const std::string video = dir.path() + "/walk.mp4";
  const auto run =
      RunProcess({kWorker, "replay", "--folds", kWalker, "--spacing", "10", "--video", video,
                  "--video-size", "160x120", "--video-fps", "10", "--video-speed", "3"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, "");  // The JSON only with --out.
  const auto probe = Probe(video);
  EXPECT_EQ(probe.at("width"), "160");
  EXPECT_EQ(probe.at("height"), "120");
  EXPECT_EQ(probe.at("nb_read_frames"), "50");  // 1,500 steps of 0.01 s at 3x: 5 s at 10 a second.
  EXPECT_NEAR(std::stod(probe.at("duration")), 5.0, 1e-6);
  EXPECT_THAT(probe.at("format_name"), HasSubstr("mp4"));
  EXPECT_FALSE(std::filesystem::exists(video + ".partial"));
  EXPECT_FALSE(std::filesystem::exists(video + ".log"));
}

TEST(ReplayVideo, AGifHasTheFramesAskedWithTheJsonBesideIt) {
  testing::TempDir dir;
  const std::string video = dir.path() + "/walk.gif";
  const std::string json = dir.path() + "/walk.json";
  const auto run =
      RunProcess({kWorker, "replay", "--folds", kWalker, "--spacing", "10", "--steps", "300",
                  "--video", video, "--video-size", "97x64", "--video-fps", "8", "--out", json});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto probe = Probe(video);
  EXPECT_EQ(probe.at("format_name"), "gif");
  EXPECT_EQ(probe.at("width"), "97");           // Odd sizes are fine in a GIF.
  EXPECT_EQ(probe.at("nb_read_frames"), "24");  // 3 s at 8 a second.
  EXPECT_EQ(Parse<pb::Trajectory>(testing::ReadWholeFile(json)).frames(0).step(), 0u);
}

TEST(ReplayVideo, FramesChangeWhereTheRobotMovesAndOnlyThere) {
  testing::TempDir dir;
  // From a still camera: only the robot's own pixels can change.
  const auto frames_of = [&dir](const std::string& pattern, const std::string& spacing) {
    const std::string video = dir.path() + "/walk-" + spacing + ".mp4";
    const auto run = RunProcess({kWorker, "replay", "--folds", pattern, "--spacing", spacing,
                                 "--video", video, "--video-size", "160x120", "--video-fps", "4",
                                 "--video-speed", "3", "--video-camera", "still"});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return Frames(video, 160, 120);
  };
  const std::vector<std::string> walking = frames_of(kWalker, "10");
  ASSERT_EQ(walking.size(), 20u);
  // From 1.5 s on, once the drop onto the ground is over (frames 0.75 s apart).
  EXPECT_GT(Changed(walking[2], walking.back()), 50);
  // A flat ribbon without motors lies still: its frames are the same.
  const std::vector<std::string> lying = frames_of(std::string(60, '.'), "60");
  ASSERT_EQ(lying.size(), 20u);
  EXPECT_LT(Changed(lying[2], lying.back()), 5);
}

TEST(ReplayVideo, BadSettingsAndAMissingEncoderAreOneLineAndLeaveNoFile) {
  testing::TempDir dir;
  const std::string video = dir.path() + "/walk.mp4";
  const std::vector<std::string> robot = {kWorker, "replay", "--folds", kWalker, "--spacing", "10"};
  const auto with = [&robot](std::vector<std::string> more, std::vector<std::string> before = {}) {
    before.insert(before.end(), robot.begin(), robot.end());
    before.insert(before.end(), more.begin(), more.end());
    return RunProcess(before);
  };
  const auto avi = with({"--video", dir.path() + "/walk.avi"});
  EXPECT_EQ(avi.exit_code, 2);
  EXPECT_THAT(avi.err, HasSubstr("walk.avi: expected a file ending in .mp4 or .gif"));
  const auto odd = with({"--video", video, "--video-size", "161x120"});
  EXPECT_EQ(odd.exit_code, 2);
  EXPECT_THAT(odd.err, HasSubstr("--video-size 161x120: an MP4 needs an even width and height"));
  const auto size = with({"--video", video, "--video-size", "big"});
  EXPECT_EQ(size.exit_code, 2);
  EXPECT_THAT(size.err, HasSubstr("expected WIDTHxHEIGHT"));
  const auto camera = with({"--video", video, "--video-camera", "orbit"});
  EXPECT_EQ(camera.exit_code, 2);
  const auto missing = with({"--video", video}, {"/usr/bin/env", "PATH=" + dir.path()});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("ffmpeg is not installed, and videos need it"));
  EXPECT_EQ(CountLines(missing.err), 1);
  const auto failing = with({"--video", video}, {"/usr/bin/env", "RIBO_FFMPEG=/bin/false"});
  EXPECT_EQ(failing.exit_code, 1);
  EXPECT_THAT(failing.err, HasSubstr("ffmpeg failed on " + video));
  for (const auto& run : {avi, odd, size, camera, missing, failing})
    EXPECT_EQ(run.out, "") << run.err;
  EXPECT_FALSE(std::filesystem::exists(video));
  EXPECT_FALSE(std::filesystem::exists(video + ".partial"));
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
