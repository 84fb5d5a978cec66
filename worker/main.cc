// ribo-worker: evaluates ribbon robots. `--connect ENDPOINT` serves a master; `eval` and
// `fold` work on files and patterns given on the command line.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <functional>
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

// Runs `handle` on every job the options describe and prints the JSON line it returns; a job it
// rejects is reported on stderr and fails the command, the others still run.
int ForEachJob(
    const std::string& command, const ribo::RobotOptions& options,
    const std::function<ribo::Result<std::string>(const ribo::v1::EvaluationJob&)>& handle) {
  auto jobs = options.Jobs();
  if (!jobs) {
    PrintError(command, jobs.error());
    return kExitBadInput;
  }
  const auto labels = options.Labels();
  int status = 0;
  for (std::size_t i = 0; i < jobs->size(); ++i) {
    const ribo::Result<std::string> line = handle((*jobs)[i]);
    if (!line) {
      PrintError(command, labels[i] + ": " + line.error());
      status = kExitBadInput;
      continue;
    }
    std::cout << *line << "\n";
  }
  return status;
}

// One JSON result per robot.
ribo::Result<std::string> EvalLine(const ribo::v1::EvaluationJob& job) {
  const ribo::v1::EvaluationResult result = ribo::EvaluateJob(job);
  if (result.status() == ribo::v1::INVALID_INPUT) return ribo::Error{result.reason()};
  return ribo::ToJsonLine(result);
}

// The folded geometry of a robot, with its collision verdict.
ribo::Result<std::string> FoldLine(const ribo::v1::EvaluationJob& job) {
  const auto request = ribo::RequestFromJob(job);
  if (!request) return ribo::Error{request.error()};
  const auto pattern = ribo::ResolveFoldPattern(*request);
  if (!pattern) return ribo::Error{pattern.error()};
  const ribo::FoldedRibbon ribbon =
      ribo::FoldRibbon(*pattern, request->layout.motor_spacing, request->folding);
  const auto collision = ribo::FindFoldCollision(ribbon, request->folding.overlap_tolerance_m);
  return ribo::ToJsonLine(ribo::FoldedRobotToProto(*pattern, ribbon, collision));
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
  std::string curve_secret;
  std::string master_key;
  app.add_option("--curve-secret", curve_secret,
                 "This worker's CURVE secret key (ribo-master keygen); needs --master-key")
      ->type_name("FILE");
  app.add_option("--master-key", master_key,
                 "The master's CURVE public key (its .pub file): talk only to that master")
      ->type_name("FILE");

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
  if (eval->parsed()) return ForEachJob("eval", eval_options, EvalLine);
  if (fold->parsed()) return ForEachJob("fold", fold_options, FoldLine);
  if (serve.endpoint.empty()) {
    std::cerr << "ribo-worker: give --connect ENDPOINT, or a command (eval, fold); see --help\n";
    return kExitBadInput;
  }
  if (curve_secret.empty() != master_key.empty()) {
    std::cerr << "ribo-worker: --curve-secret and --master-key go together\n";
    return kExitBadInput;
  }
  if (!curve_secret.empty()) {
    if (!ribo::CurveAvailable()) {
      std::cerr << "ribo-worker: this libzmq was built without CURVE\n";
      return kExitBadInput;
    }
    ribo::Result<ribo::CurveKeyPair> own = ribo::ReadSecretKeyFile(curve_secret);
    if (!own) {
      std::cerr << "ribo-worker: --curve-secret " << own.error() << "\n";
      return kExitBadInput;
    }
    ribo::Result<std::string> master = ribo::ReadPublicKeyFile(master_key);
    if (!master) {
      std::cerr << "ribo-worker: --master-key " << master.error() << "\n";
      return kExitBadInput;
    }
    serve.curve = ribo::ServeOptions::Curve{std::move(own).value(), std::move(master).value()};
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
