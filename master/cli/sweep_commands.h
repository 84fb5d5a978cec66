// `ribo-master run` and `resume`: the command-line shell over RunSweep.
#pragma once

#include <CLI/CLI.hpp>

#include "master/sweep/run_sweep.h"

namespace ribo {

class SweepCommands {
 public:
  explicit SweepCommands(CLI::App& app);
  bool parsed() const { return run_->parsed() || resume_->parsed(); }
  // Sets up logging, signals, and runs the sweep. REQUIRES: parsed().
  int Run();

 private:
  void AddShared(CLI::App& command);

  CLI::App* run_ = nullptr;
  CLI::App* resume_ = nullptr;
  std::string sweep_file_;
  std::string log_file_;
  std::string log_level_ = "info";
  bool no_cache_ = false;
  SweepRunOptions options_;
};

}  // namespace ribo
