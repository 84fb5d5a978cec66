// The progress of a sweep directory for the command line.
#include "master/cli/status_command.h"

#include <cstdio>
#include <filesystem>

#include "common/cli/exit_status.h"
#include "common/proto/message_io.h"
#include "master/sweep/sweep_dir.h"
#include "master/sweep/sweep_progress.h"

namespace ribo {

namespace pb = ::ribo::v1;

StatusCommand::StatusCommand(CLI::App& app) {
  command_ = app.add_subcommand(
      "status",
      "Print how many runs and run-generations of each treatment a sweep directory holds; "
      "reads only, so it may run beside the sweep's master");
  command_->add_option("dir", dir_, "The sweep's output directory")->required();
  command_->add_flag("--json", json_,
                     "Print one line of JSON (ribo.v1.SweepStatus) instead of the table");
}

int StatusCommand::Run() const {
  constexpr const char* kTool = "ribo-master status";
  Result<SweepOnDisk> sweep = ReadSweepDir(dir_);
  if (!sweep) return ReportError(kTool, sweep.failure());
  const std::vector<TreatmentProgress> progress = SweepProgress(sweep->plan, sweep->checkpoints);
  const bool done = std::filesystem::exists(sweep->dir.path() + "/summary.csv");
  if (json_) {
    pb::SweepStatus status;
    *status.mutable_sweep() = Provenance(sweep->dir, sweep->plan);
    for (const TreatmentProgress& t : progress) {
      pb::TreatmentStatus* out = status.add_treatments();
      out->set_name(t.name);
      out->set_runs(t.runs);
      out->set_runs_started(t.runs_started);
      out->set_runs_finished(t.runs_finished);
      out->set_run_generations_done(static_cast<std::uint32_t>(t.run_generations_done));
      out->set_run_generations(static_cast<std::uint32_t>(t.run_generations));
    }
    status.set_done(done);
    std::printf("%s\n", ToJsonLine(status).c_str());
  } else {
    std::fputs(ProgressTable(progress).c_str(), stdout);
    std::printf("%s\n", done ? "sweep done: summary.csv written" : "sweep not done");
  }
  return done ? kExitDone : kExitNotDone;
}

}  // namespace ribo
