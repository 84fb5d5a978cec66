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
  Result<SweepDir> dir = SweepDir::Open(dir_);
  if (!dir) return ReportError(kTool, dir.failure());
  Result<std::string> text = dir->SweepText();
  if (!text) return ReportError(kTool, text.failure());
  Result<SweepPlan> plan = ParseSweep(*text, dir->path() + "/sweep.txtpb");
  if (!plan) return ReportError(kTool, plan.failure());
  Result<std::map<std::uint32_t, ::ribo::v1::RunCheckpoint>> checkpoints = dir->LoadCheckpoints();
  if (!checkpoints) return ReportError(kTool, checkpoints.failure());
  std::fputs(ProgressTable(SweepProgress(*plan, *checkpoints)).c_str(), stdout);
  const bool done = std::filesystem::exists(dir->path() + "/summary.csv");
  std::printf("%s\n", done ? "sweep done: summary.csv written" : "sweep not done");
  return kExitDone;
}

}  // namespace ribo
