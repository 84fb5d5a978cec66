// ribo-worker: evaluates ribbon robots. `--connect ENDPOINT` serves a master; `eval` and
// `fold` work on files and patterns given on the command line.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <iostream>

#include "common/proto/convert.h"
#include "common/proto/message_io.h"
#include "common/ribbon/fold_collision.h"
#include "common/ribbon/geometry.h"
#include "worker/cli/robot_options.h"
#include "worker/evaluate_job.h"
#include "worker/serve/serve.h"

namespace {

constexpr int kExitBadInput = 2;

std::atomic<bool> stop_requested{false};
extern "C" void RequestStop(int /*signal*/) { stop_requested = true; }

void PrintError(const std::string& command, const std::string& message) {
  std::cerr << "ribo-worker " << command << ": " << message << "\n";
}

// Prints one JSON result per job; any invalid job is reported on stderr and fails the command.
int RunEval(const ribo::RobotOptions& options) {
  auto jobs = options.Jobs();
  if (!jobs) {
    PrintError("eval", jobs.error());
    return kExitBadInput;
  }
  const auto labels = options.Labels();
  int status = 0;
  for (std::size_t i = 0; i < jobs->size(); ++i) {
    const ribo::v1::EvaluationResult result = ribo::EvaluateJob((*jobs)[i]);
    if (result.status() == ribo::v1::INVALID_INPUT) {
      PrintError("eval", labels[i] + ": " + result.reason());
      status = kExitBadInput;
      continue;
    }
    std::cout << ribo::ToJsonLine(result) << "\n";
  }
  return status;
}

// Prints the folded geometry of each robot, with its collision verdict.
int RunFold(const ribo::RobotOptions& options) {
  auto jobs = options.Jobs();
  if (!jobs) {
    PrintError("fold", jobs.error());
    return kExitBadInput;
  }
  const auto labels = options.Labels();
  int status = 0;
  for (std::size_t i = 0; i < jobs->size(); ++i) {
    auto request = ribo::RequestFromJob((*jobs)[i]);
    auto pattern = request ? ribo::ResolveFoldPattern(*request)
                           : ribo::Result<ribo::FoldPattern>(ribo::Error{request.error()});
    if (!pattern) {
      PrintError("fold", labels[i] + ": " + pattern.error());
      status = kExitBadInput;
      continue;
    }
    const std::uint32_t k = request->layout.motor_spacing;
    const ribo::FoldedRibbon ribbon = ribo::FoldRibbon(*pattern, k, request->folding);
    const auto collision = ribo::FindFoldCollision(ribbon, request->folding.overlap_tolerance_m);
    std::cout << ribo::ToJsonLine(ribo::FoldedRobotToProto(*pattern, ribbon, collision)) << "\n";
  }
  return status;
}

int Main(int argc, char** argv) {
  CLI::App app{"ribo-worker: folds ribbon robots, simulates them in ODE and scores their walk"};
  app.require_subcommand(0, 1);
  ribo::ServeOptions serve;
  std::string log_level = "info";
  app.add_option("--connect", serve.endpoint, "Serve the master at ENDPOINT (tcp://HOST:PORT)")
      ->type_name("ENDPOINT");
  app.add_option("--credit", serve.credit, "Jobs held at once: one running, the rest queued")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app.add_flag("--exit-with-master", serve.exit_on_goodbye,
               "Exit when the master ends its sweep (for workers a master starts itself)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->capture_default_str();

  CLI::App* eval =
      app.add_subcommand("eval", "Evaluate genomes or fold patterns; one JSON line each");
  const ribo::RobotOptions eval_options(*eval);
  CLI::App* fold = app.add_subcommand(
      "fold", "Print the folded geometry as JSON: segments, motors, collision verdict");
  const ribo::RobotOptions fold_options(*fold);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (eval->parsed()) return RunEval(eval_options);
  if (fold->parsed()) return RunFold(fold_options);
  if (serve.endpoint.empty()) {
    std::cerr << "ribo-worker: give --connect ENDPOINT, or a command (eval, fold); see --help\n";
    return kExitBadInput;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("%Y-%m-%d %H:%M:%S.%e [worker %P] %l: %v");
  std::signal(SIGTERM, RequestStop);
  std::signal(SIGINT, RequestStop);
  return ribo::Serve(serve, stop_requested);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {  // Third-party failures (allocation, protobuf, ODE).
    std::cerr << "ribo-worker: " << e.what() << "\n";
    return 1;
  }
}
