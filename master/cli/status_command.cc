// The progress of a sweep directory for the command line.
#include "master/cli/status_command.h"

#include <cstdio>
#include <filesystem>

#include "common/cli/exit_status.h"
#include "master/sweep/sweep_dir.h"
#include "master/sweep/sweep_progress.h"

namespace ribo {

StatusCommand::StatusCommand(CLI::App& app) {
  command_ = app.add_subcommand(
      "status",
      "Print how many runs and run-generations of each treatment a sweep directory holds; "
      "reads only, so it may run beside the sweep's master");
  command_->add_option("dir", dir_, "The sweep's output directory")->required();
}

int StatusCommand::Run() const {
  constexpr const char* kTool = "ribo-master status";
  Result<SweepOnDisk> sweep = ReadSweepDir(dir_);
  if (!sweep) return ReportError(kTool, sweep.failure());
  std::fputs(ProgressTable(SweepProgress(sweep->plan, sweep->checkpoints)).c_str(), stdout);
  const bool done = std::filesystem::exists(sweep->dir.path() + "/summary.csv");
  std::printf("%s\n", done ? "sweep done: summary.csv written" : "sweep not done");
  return kExitDone;
}

}  // namespace ribo
