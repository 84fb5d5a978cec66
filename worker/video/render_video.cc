#include "worker/video/render_video.h"

#include <algorithm>
#include <cmath>

#include "worker/video/camera.h"
#include "worker/video/replay_scene.h"

namespace ribo {
namespace pb = ::ribo::v1;

std::vector<std::size_t> FrameSchedule(const pb::Trajectory& trajectory, double fps, double speed) {
  const int recorded = trajectory.frames_size();
  if (recorded == 0) return {};
  const double step_s = trajectory.time_step_s() > 0 ? trajectory.time_step_s() : 0.01;
  const double duration_s = trajectory.frames(recorded - 1).step() * step_s;
  const auto count = static_cast<std::size_t>(std::max(1.0, std::round(duration_s * fps / speed)));
  std::vector<std::size_t> schedule;
  schedule.reserve(count);
  std::size_t at = 0;
  for (std::size_t k = 0; k < count; ++k) {
    // In steps, with a margin for rounding, so that 4 steps a frame lands on every 4th step.
    const double step = static_cast<double>(k) * speed / fps / step_s + 1e-6;
    while (at + 1 < static_cast<std::size_t>(recorded) &&
           trajectory.frames(static_cast<int>(at + 1)).step() <= step) {
      ++at;
    }
    schedule.push_back(at);
  }
  return schedule;
}

Status RenderVideo(const pb::Trajectory& trajectory, const VideoSettings& settings,
                   const std::function<Status(const Image&)>& sink,
                   const std::function<void(std::size_t, std::size_t)>& progress) {
  const std::vector<std::size_t> schedule = FrameSchedule(trajectory, settings.fps, settings.speed);
  if (schedule.empty()) return Error{"the replay has no frames"};
  const ReplayScene scene(trajectory);
  std::vector<Eigen::AlignedBox3d> bounds;  // Of the robot in each video frame.
  bounds.reserve(schedule.size());
  for (std::size_t frame : schedule) bounds.push_back(scene.RobotBounds(frame));
  FollowCamera camera(bounds.front(), settings.camera_lag_s);
  Camera still;
  if (!settings.camera_follows) {
    Eigen::AlignedBox3d walk;
    for (const Eigen::AlignedBox3d& b : bounds) walk.extend(b);
    still = FramingToFit(walk, static_cast<double>(settings.width) / settings.height);
  }
  const double frame_s = settings.speed / settings.fps;
  for (std::size_t k = 0; k < schedule.size(); ++k) {
    const Camera view =
        settings.camera_follows ? camera.Next(bounds[k], k == 0 ? 0.0 : frame_s) : still;
    if (auto sent = sink(
            scene.Render(schedule[k], view, settings.width, settings.height, settings.supersample));
        !sent) {
      return sent;
    }
    if (progress) progress(k + 1, schedule.size());
  }
  return Status::Ok();
}

}  // namespace ribo
