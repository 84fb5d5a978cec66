// `ribo-worker export`: one folded robot, as folded and before simulation, as a triangle mesh
// (STL, OBJ) for 3D printing, or as the instructions of a ribbon printer that bends it (CSV,
// G-code; docs/model.md "Printing").
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "worker/cli/robot_options.h"

namespace ribo {

class ExportCommand {
 public:
  // Adds the command and its options to `app`.
  explicit ExportCommand(CLI::App& app);

  bool parsed() const { return command_->parsed(); }
  // The exit status.
  int Run() const;

 private:
  CLI::App* command_;
  std::unique_ptr<RobotOptions> robot_;
  std::string format_;
  std::string units_ = "m";
  std::string out_;
  bool per_segment_ = false;
};

}  // namespace ribo
