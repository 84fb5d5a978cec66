// The database from the checkpoints: every generation, run and champion, and the summary of a
// done sweep. What only the master's loop knew (cache hits, worker seconds) is NULL.
#include "master/cli/export_command.h"

#include <cstdio>
#include <filesystem>
#include <optional>
#include <vector>

#include "common/cli/exit_status.h"
#include "master/sweep/sweep_database.h"
#include "master/sweep/sweep_dir.h"

namespace ribo {

ExportCommand::ExportCommand(CLI::App& app) {
  command_ = app.add_subcommand(
      "export",
      "Make a sweep's SQLite database (as DIR/results.sqlite) from its checkpoints and run "
      "files: for sweeps made before it existed; reads only, so it may run beside the master");
  command_->add_option("dir", dir_, "The sweep's output directory")->required();
  command_->add_option("--sqlite", sqlite_, "The database to write (a new file)")->required();
}

int ExportCommand::Run() const {
  constexpr const char* kTool = "ribo-master export";
  if (std::filesystem::exists(sqlite_)) {
    return ReportError(kTool, Error{sqlite_ + ": exists; export writes a new database"});
  }
  Result<SweepOnDisk> sweep = ReadSweepDir(dir_);
  if (!sweep) return ReportError(kTool, sweep.failure());
  Result<std::string> text = sweep->dir.SweepText();
  if (!text) return ReportError(kTool, text.failure());
  Result<SweepDatabase> database = SweepDatabase::Open(
      sqlite_, sweep->plan, *text, Provenance(sweep->dir, sweep->plan), sweep->checkpoints);
  if (!database) return ReportError(kTool, database.failure());
  if (std::filesystem::exists(sweep->dir.path() + "/summary.csv")) {
    std::vector<std::optional<double>> final_best(sweep->plan.runs.size());
    for (const auto& [run, checkpoint] : sweep->checkpoints) {
      if (run < final_best.size() && checkpoint.generations_size() >= 1 &&
          static_cast<std::uint32_t>(checkpoint.generations_size()) >= sweep->plan.generations) {
        final_best[run] = checkpoint.best_fitness();
      }
    }
    if (Status written = database->WriteSummary(final_best); !written)
      return ReportError(kTool, written.failure());
  }
  std::printf("%s\n", sqlite_.c_str());
  return kExitDone;
}

}  // namespace ribo
