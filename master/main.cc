// ribo-master: runs CPPN-NEAT. `run` and `resume` drive sweeps of ribbon-robot experiments over
// workers; `xor` and `fold-target` prove the engine on problems with known solutions.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>

#include "common/cli/exit_status.h"
#include "common/cli/guarded_main.h"
#include "common/cli/message_options.h"
#include "common/cli/version.h"
#include "master/cli/keygen_command.h"
#include "master/cli/report_command.h"
#include "master/cli/status_command.h"
#include "master/cli/sweep_commands.h"
#include "master/domains/fold_target.h"
#include "master/domains/trials.h"
#include "master/domains/xor.h"
#include "master/neat/neat_proto.h"

namespace {

// The options of a trials command: how many runs, from which seed, for how long, and every
// NEAT parameter.
struct TrialOptions {
  std::uint32_t runs = 100;
  std::uint64_t seed = 1;
  std::uint32_t generations = 500;
  std::unique_ptr<ribo::MessageOptions> neat;

  explicit TrialOptions(CLI::App& command) {
    command.add_option("--runs", runs, "Independent runs")->capture_default_str();
    command.add_option("--seed", seed, "Seed of the sweep; run r uses a seed derived from it")
        ->capture_default_str();
    command.add_option("--generations", generations, "Give up on a run after this many")
        ->capture_default_str();
    neat = std::make_unique<ribo::MessageOptions>(command, ribo::v1::NeatConfig(), "NEAT");
  }
};

int RunTrialCommand(const std::string& name, const ribo::Problem& problem,
                    const TrialOptions& options) {
  ribo::v1::NeatConfig message;
  const std::string tool = "ribo-master " + name;
  if (const ribo::Status applied = options.neat->Apply(&message); !applied) {
    return ribo::ReportError(tool, applied.failure());
  }
  const auto config = ribo::NeatConfigFromProto(message);
  if (!config) return ribo::ReportError(tool, config.failure());
  const auto outcomes =
      ribo::RunTrials(problem, *config, options.runs, options.seed, options.generations);
  if (!outcomes) return ribo::ReportError(tool, outcomes.failure());
  const ribo::TrialSummary s = ribo::Summarize(*outcomes);
  std::printf("%s: %u runs, seed %llu, at most %u generations of %u\n", name.c_str(), s.runs,
              static_cast<unsigned long long>(options.seed), options.generations,
              config->population_size);
  std::printf("solved: %u of %u (%.1f%%)\n", s.solved, s.runs,
              s.runs == 0 ? 0.0 : 100.0 * s.solved / s.runs);
  std::printf("evaluations to solve: mean %.1f, median %.1f\n", s.mean_evaluations,
              s.median_evaluations);
  std::printf("generations to solve: mean %.2f, median %.1f\n", s.mean_generations,
              s.median_generations);
  std::printf("hidden nodes of solutions: mean %.2f\n", s.mean_hidden_nodes);
  return ribo::kExitDone;
}

int Main(int argc, char** argv) {
  CLI::App app{"ribo-master: evolves ribbon robot CPPNs with NEAT"};
  app.set_version_flag("--version", ribo::VersionLine("ribo-master"));
  app.require_subcommand(1);

  CLI::App* xor_command =
      app.add_subcommand("xor", "Solve XOR many times; print the share solved and the cost");
  const TrialOptions xor_options(*xor_command);
  CLI::App* fold_command = app.add_subcommand(
      "fold-target", "Evolve a ribbon CPPN to fold a known target pattern, many times");
  const TrialOptions fold_options(*fold_command);
  ribo::SweepCommands sweeps(app);
  const ribo::KeygenCommand keygen(app);
  ribo::ReportCommand report(app);
  const ribo::StatusCommand status(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return ribo::ExitForParseError(app, e, "ribo-master");
  }

  if (sweeps.parsed()) return sweeps.Run();
  if (keygen.parsed()) return keygen.Run();
  if (report.parsed()) return report.Run();
  if (status.parsed()) return status.Run();
  if (xor_command->parsed()) return RunTrialCommand("xor", ribo::XorProblem(), xor_options);
  return RunTrialCommand("fold-target", ribo::FoldTargetProblem(ribo::DefaultFoldTarget()),
                         fold_options);
}

}  // namespace

int main(int argc, char** argv) { return ribo::GuardedMain("ribo-master", &Main, argc, argv); }
