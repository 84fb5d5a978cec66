// `ribo-worker replay`: one robot simulated as `eval` simulates it, its poses recorded as a
// ribo.v1.Trajectory (JSON, for the report's 3D view) and, with --video, rendered as an MP4 or
// GIF of that view.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "worker/cli/robot_options.h"
#include "worker/video/render_video.h"

namespace ribo {

class ReplayCommand {
 public:
  // Adds the command and its options to `app`.
  explicit ReplayCommand(CLI::App& app);

  bool parsed() const { return command_->parsed(); }
  // The exit status.
  int Run() const;

 private:
  CLI::App* command_;
  std::unique_ptr<RobotOptions> robot_;
  std::uint32_t every_steps_ = 5;
  std::string out_ = "-";
  CLI::Option* out_option_ = nullptr;
  std::string video_;
  std::string video_size_ = "640x360";
  std::string video_camera_ = "follow";
  VideoSettings video_settings_;
};

}  // namespace ribo
