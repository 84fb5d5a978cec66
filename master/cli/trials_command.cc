#include "master/cli/trials_command.h"

#include <cstdio>
#include <utility>

#include "common/cli/exit_status.h"
#include "master/domains/trials.h"
#include "master/neat/neat_proto.h"

namespace ribo {

TrialsCommand::TrialsCommand(CLI::App& app, const std::string& name, const std::string& description,
                             std::function<Problem()> problem)
    : command_(app.add_subcommand(name, description)), name_(name), problem_(std::move(problem)) {
  command_->add_option("--runs", runs_, "Independent runs")->capture_default_str();
  command_->add_option("--seed", seed_, "Seed of the sweep; run r uses a seed derived from it")
      ->capture_default_str();
  command_->add_option("--generations", generations_, "Give up on a run after this many")
      ->capture_default_str();
  neat_ = std::make_unique<MessageOptions>(*command_, v1::NeatConfig(), "NEAT");
}

int TrialsCommand::Run() const {
  v1::NeatConfig message;
  const std::string tool = "ribo-master " + name_;
  if (const Status applied = neat_->Apply(&message); !applied) {
    return ReportError(tool, applied.failure());
  }
  const auto config = NeatConfigFromProto(message);
  if (!config) return ReportError(tool, config.failure());
  const auto outcomes = RunTrials(problem_(), *config, runs_, seed_, generations_);
  if (!outcomes) return ReportError(tool, outcomes.failure());
  const TrialSummary s = Summarize(*outcomes);
  std::printf("%s: %u runs, seed %llu, at most %u generations of %u\n", name_.c_str(), s.runs,
              static_cast<unsigned long long>(seed_), generations_, config->population_size);
  std::printf("solved: %u of %u (%.1f%%)\n", s.solved, s.runs,
              s.runs == 0 ? 0.0 : 100.0 * s.solved / s.runs);
  std::printf("evaluations to solve: mean %.1f, median %.1f\n", s.mean_evaluations,
              s.median_evaluations);
  std::printf("generations to solve: mean %.2f, median %.1f\n", s.mean_generations,
              s.median_generations);
  std::printf("hidden nodes of solutions: mean %.2f\n", s.mean_hidden_nodes);
  return kExitDone;
}

}  // namespace ribo
