#include "worker/cli/replay_command.h"

#include <cstdio>

#include "common/cli/exit_status.h"
#include "common/cli/progress_bar.h"
#include "common/proto/convert.h"
#include "common/proto/message_io.h"
#include "worker/cli/write_output.h"
#include "worker/job/evaluate_job.h"
#include "worker/replay/trajectory_recorder.h"
#include "worker/video/video_file.h"

namespace ribo {
namespace pb = ::ribo::v1;
namespace {

int Fail(const Error& error) { return ReportError("ribo-worker replay", error); }

// The job simulated with its poses recorded every `every_steps` steps.
Result<pb::Trajectory> Record(const pb::EvaluationJob& job, std::uint32_t every_steps,
                              const std::string& label) {
  TrajectoryRecorder recorder(every_steps);
  const pb::EvaluationResult result = EvaluateJob(job, &recorder);
  if (result.status() == pb::INVALID_INPUT) return Error{label + ": " + result.reason()};
  pb::Trajectory trajectory = std::move(recorder).Finish(result, job.simulation().time_step_s());
  // The job was valid, so its physics are.
  if (const auto physics = PhysicsFromProto(job.simulation());
      physics && physics->terrain.kind != TerrainKind::kFlat) {
    *trajectory.mutable_terrain() = TerrainToProto(Terrain(physics->terrain));
  }
  return trajectory;
}

}  // namespace

ReplayCommand::ReplayCommand(CLI::App& app)
    : command_(app.add_subcommand(
          "replay",
          "Simulate one robot as eval does and record every body's pose: one JSON object "
          "(ribo.v1.Trajectory) with the result, the bodies' boxes, the motors and the frames; "
          "or, with --video, a video of the report's 3D view of it")),
      robot_(std::make_unique<RobotOptions>(*command_)) {
  command_
      ->add_option("--every", every_steps_,
                   "Record every N-th step (step 0 and the last step always)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000))
      ->group("Output");
  out_option_ = command_->add_option("--out", out_, "Write to FILE; - is stdout")
                    ->type_name("FILE")
                    ->capture_default_str()
                    ->group("Output");
  command_
      ->add_option("--video", video_,
                   "Also render the replay as a video, FILE.mp4 (H.264) or FILE.gif (looping), "
                   "with ffmpeg; the JSON is then written only if --out is given")
      ->type_name("FILE")
      ->group("Video");
  command_->add_option("--video-size", video_size_, "WIDTHxHEIGHT in pixels")
      ->capture_default_str()
      ->group("Video");
  command_->add_option("--video-fps", video_settings_.fps, "Frames per second of video")
      ->capture_default_str()
      ->group("Video");
  command_
      ->add_option("--video-speed", video_settings_.speed,
                   "Simulated seconds per second of video (3 plays 15 s in 5 s)")
      ->capture_default_str()
      ->group("Video");
  command_
      ->add_option("--video-camera", video_camera_,
                   "follow (the robot, from the 3D view's first angle) or still (one view of "
                   "the whole walk; a smaller GIF, since only the robot's pixels change)")
      ->check(CLI::IsMember({"follow", "still"}))
      ->capture_default_str()
      ->group("Video");
}

int ReplayCommand::Run() const {
  const auto job = robot_->OneJob();
  if (!job) return Fail(job.failure());
  const std::string label = robot_->Labels().front();
  VideoSettings settings = video_settings_;
  settings.camera_follows = video_camera_ == "follow";
  if (!video_.empty()) {
    // Every video option checked before the simulation runs.
    if (auto size = ParseVideoSize(video_size_, &settings); !size) return Fail(size.failure());
    Result<VideoFormat> format = VideoFormatOf(video_);
    if (!format) return Fail(format.failure());
    if (auto checked = CheckVideoSettings(settings, *format); !checked)
      return Fail(checked.failure());
    if (auto ffmpeg = FindFfmpeg(); !ffmpeg) return Fail(ffmpeg.failure());
  }
  if (video_.empty() || out_option_->count() > 0) {
    Result<pb::Trajectory> trajectory = Record(*job, every_steps_, label);
    if (!trajectory) return Fail(trajectory.failure());
    if (auto written = WriteOutput(out_, ToJsonLine(*trajectory) + "\n"); !written)
      return Fail(written.failure());
  }
  if (!video_.empty()) {
    // Every step, so that any frame rate shows the poses of its own times.
    Result<pb::Trajectory> trajectory = Record(*job, 1, label);
    if (!trajectory) return Fail(trajectory.failure());
    ProgressBar bar("video " + video_, stderr);
    const Status written =
        WriteVideoFile(*trajectory, video_, settings,
                       [&bar](std::size_t done, std::size_t total) { bar.Update(done, total); });
    if (!written) return Fail(written.failure());
  }
  return kExitDone;
}

}  // namespace ribo
