// ribo-master: runs CPPN-NEAT. `run` and `resume` drive sweeps of ribbon-robot experiments over
// workers; `xor` and `fold-target` prove the engine on problems with known solutions.
#include <CLI/CLI.hpp>

#include "common/cli/exit_status.h"
#include "common/cli/guarded_main.h"
#include "common/cli/version.h"
#include "master/cli/export_command.h"
#include "master/cli/keygen_command.h"
#include "master/cli/report_command.h"
#include "master/cli/status_command.h"
#include "master/cli/sweep_commands.h"
#include "master/cli/trials_command.h"
#include "master/domains/fold_target.h"
#include "master/domains/xor.h"

namespace {

int Main(int argc, char** argv) {
  CLI::App app{"ribo-master: evolves ribbon robot CPPNs with NEAT"};
  app.set_version_flag("--version", ribo::VersionLine("ribo-master"));
  app.require_subcommand(1);

  const ribo::TrialsCommand xor_trials(
      app, "xor", "Solve XOR many times; print the share solved and the cost", ribo::XorProblem);
  const ribo::TrialsCommand fold_trials(
      app, "fold-target", "Evolve a ribbon CPPN to fold a known target pattern, many times",
      [] { return ribo::FoldTargetProblem(ribo::DefaultFoldTarget()); });
  ribo::SweepCommands sweeps(app);
  const ribo::KeygenCommand keygen(app);
  ribo::ReportCommand report(app);
  const ribo::StatusCommand status(app);
  const ribo::ExportCommand export_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return ribo::ExitForParseError(app, e, "ribo-master");
  }

  if (sweeps.parsed()) return sweeps.Run();
  if (keygen.parsed()) return keygen.Run();
  if (report.parsed()) return report.Run();
  if (status.parsed()) return status.Run();
  if (export_command.parsed()) return export_command.Run();
  if (xor_trials.parsed()) return xor_trials.Run();
  return fold_trials.Run();
}

}  // namespace

int main(int argc, char** argv) { return ribo::GuardedMain("ribo-master", &Main, argc, argv); }
