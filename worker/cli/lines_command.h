// `ribo-worker eval` and `ribo-worker fold`: a JSON line per robot the options give, its
// evaluation or its folded geometry with the fold check's verdict. A robot that cannot be
// evaluated is reported on stderr and fails the command; the others still run.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>

#include "worker/cli/robot_options.h"

namespace ribo {

class LinesCommand {
 public:
  enum class Line : std::uint8_t { kEvaluation, kFoldedGeometry };

  // Adds `eval` (kEvaluation) or `fold` (kFoldedGeometry) and its options to `app`.
  LinesCommand(CLI::App& app, Line line);

  bool parsed() const { return command_->parsed(); }
  // The exit status.
  int Run() const;

 private:
  Line line_;
  CLI::App* command_;
  std::unique_ptr<RobotOptions> robot_;
};

}  // namespace ribo
