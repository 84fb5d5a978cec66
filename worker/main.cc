// ribo-worker: evaluates ribbon robots. `--connect ENDPOINT` serves a master; `eval`, `fold`,
// `replay` and `export` work on files and patterns given on the command line.
#include <CLI/CLI.hpp>

#include "common/cli/exit_status.h"
#include "common/cli/guarded_main.h"
#include "common/cli/stop_signal.h"
#include "common/cli/version.h"
#include "worker/cli/export_command.h"
#include "worker/cli/lines_command.h"
#include "worker/cli/replay_command.h"
#include "worker/cli/serve_command.h"

namespace {

int Main(int argc, char** argv) {
  CLI::App app{"ribo-worker: folds ribbon robots, simulates them in ODE and scores their walk"};
  app.set_version_flag("--version", ribo::VersionLine("ribo-worker"));
  app.require_subcommand(0, 1);
  const ribo::ServeCommand serve(app);
  const ribo::LinesCommand eval(app, ribo::LinesCommand::Line::kEvaluation);
  const ribo::LinesCommand fold(app, ribo::LinesCommand::Line::kFoldedGeometry);
  const ribo::ReplayCommand replay(app);
  const ribo::ExportCommand mesh(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return ribo::ExitForParseError(app, e, "ribo-worker");
  }
  if (eval.parsed()) return eval.Run();
  if (fold.parsed()) return fold.Run();
  if (replay.parsed()) return replay.Run();
  if (mesh.parsed()) return mesh.Run();
  ribo::InstallStopHandlers();
  const int status = serve.Run(ribo::StopRequested());
  // Stopped by a signal rather than by the master's goodbye: say which, as the master does.
  return status == ribo::kServeStopped && ribo::StopRequested() ? ribo::StoppedExitStatus()
                                                                : status;
}

}  // namespace

int main(int argc, char** argv) { return ribo::GuardedMain("ribo-worker", &Main, argc, argv); }
