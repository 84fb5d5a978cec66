// A replay as a sequence of video frames: which recorded frame each video frame shows, and
// the frames rendered in order with the camera following the robot. Pure: frames go to a
// sink; the file is video_file.h's.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "common/util/result.h"
#include "ribo/v1/ribo.pb.h"
#include "worker/video/raster.h"

namespace ribo {

struct VideoSettings {
  int width = 640;  // Pixels.
  int height = 360;
  double fps = 25;      // Video frames per second.
  double speed = 1;     // Simulated seconds per second of video.
  int supersample = 2;  // Samples per pixel along each axis (antialiasing).
  // The camera follows the robot (lagging by camera_lag_s of simulated time), or stands still
  // where the whole walk just fits the frame, seen from the 3D view's direction.
  bool camera_follows = true;
  double camera_lag_s = 0.5;
};

// The recorded frame each video frame shows: video frame k shows simulated time
// k * speed / fps, by the last recorded frame at or before it. A replay of T simulated seconds
// gives round(T * fps / speed) frames, at least one. REQUIRES: fps, speed > 0.
std::vector<std::size_t> FrameSchedule(const ::ribo::v1::Trajectory& trajectory, double fps,
                                       double speed);

// Renders the schedule's frames and hands each to `sink`, stopping at its first failure.
// `progress(done, total)` is called after each frame if set. REQUIRES: the trajectory has a
// frame; settings within their ranges.
Status RenderVideo(const ::ribo::v1::Trajectory& trajectory, const VideoSettings& settings,
                   const std::function<Status(const Image&)>& sink,
                   const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace ribo
