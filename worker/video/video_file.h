// A replay written as a video file: MP4 (H.264, for talks and papers) or a looping GIF (for
// pages and slides), chosen by the file's extension. Frames go as raw RGB on a pipe to
// ffmpeg, which this starts (RIBO_FFMPEG names another binary); the file appears under its
// name only when it is complete.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "common/util/result.h"
#include "ribo/v1/ribo.pb.h"
#include "worker/video/render_video.h"

namespace ribo {

enum class VideoFormat { kMp4, kGif };

// By the extension: .mp4 or .gif.
Result<VideoFormat> VideoFormatOf(const std::string& path);

// The settings a video can be made with: a size of 16 to 3840 x 2160 pixels (even for MP4,
// whose colour planes are halved), 1 to 120 frames a second, a speed of 0.01 to 100.
Status CheckVideoSettings(const VideoSettings& settings, VideoFormat format);

// "WxH" as two sizes, for the command line.
Status ParseVideoSize(const std::string& text, VideoSettings* settings);

// The ffmpeg this uses, or an error that says how to install it.
Result<std::string> FindFfmpeg();

// Renders `trajectory` into `path`. On failure no file is left at `path`; ffmpeg's messages
// are kept at path + ".log" and quoted in the error.
Status WriteVideoFile(const ::ribo::v1::Trajectory& trajectory, const std::string& path,
                      const VideoSettings& settings,
                      const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace ribo
