// `ribo-master run`, `resume` and `rescore`: the command-line shell over RunSweep and
// RunRescore, which reach workers the same way.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>

#include "common/cli/message_options.h"
#include "master/sweep/run_rescore.h"
#include "master/sweep/run_sweep.h"

namespace ribo {

class SweepCommands {
 public:
  explicit SweepCommands(CLI::App& app);
  bool parsed() const { return run_->parsed() || resume_->parsed() || rescore_->parsed(); }
  // Sets up logging, signals, and runs the sweep. REQUIRES: parsed().
  int Run();

 private:
  void AddShared(CLI::App& command);         // run and resume.
  void AddWorkerOptions(CLI::App& command);  // All three: how workers are reached, and logs.
  int Rescore();

  CLI::App* run_ = nullptr;
  CLI::App* resume_ = nullptr;
  CLI::App* rescore_ = nullptr;
  std::string sweep_file_;
  std::string log_file_;
  std::string log_level_ = "info";
  bool verbose_ = false;
  bool no_cache_ = false;
  bool no_database_ = false;
  SweepRunOptions options_;
  RescoreRunOptions rescore_options_;
  std::unique_ptr<MessageOptions> rescore_settings_;
};

}  // namespace ribo
