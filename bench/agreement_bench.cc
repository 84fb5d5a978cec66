// ribo-bench-agreement: how far a change of the simulation moves the results, measured against
// the model's own arbitrariness. The baseline is the default simulation; the yardstick is the
// baseline again with another ode_seed (which only reorders QuickStep's constraints, an equally
// valid simulation of the same robot); the candidate is the baseline with the changes given on
// the command line (engine, solver iterations, contact points). The robots are random legal
// patterns or, with --robots, robots evolution produced. It prints, per configuration and
// pooled, the measures and bounds of tests/worker/engine_comparison_test.cc for the candidate
// and the yardstick. A figure printer: it asserts nothing.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/pattern_set.h"
#include "bench/recorded_robots.h"
#include "common/cli/guarded_main.h"
#include "common/proto/message_io.h"
#include "common/util/rng.h"
#include "common/util/sample_statistics.h"
#include "worker/sim/evaluate.h"

namespace ribo {
namespace {

constexpr std::uint32_t kEarlySteps = 100;  // One simulated second, before chaos has grown.

// Paired results of the passing patterns: fitness after all steps, and the distance of the
// centre of mass from the baseline's after kEarlySteps.
struct Samples {
  std::vector<double> baseline;
  std::vector<double> candidate;
  std::vector<double> yardstick;
  std::vector<double> early_candidate;
  std::vector<double> early_yardstick;
  int rejected = 0;  // By the fold check (both must agree, or the candidate changed the model).
  int unstable = 0;  // Patterns left out because one of the runs was unstable.
  int verdicts_differ = 0;

  void Append(const Samples& other) {
    const auto append = [](std::vector<double>& to, const std::vector<double>& from) {
      to.insert(to.end(), from.begin(), from.end());
    };
    append(baseline, other.baseline);
    append(candidate, other.candidate);
    append(yardstick, other.yardstick);
    append(early_candidate, other.early_candidate);
    append(early_yardstick, other.early_yardstick);
    rejected += other.rejected;
    unstable += other.unstable;
    verdicts_differ += other.verdicts_differ;
  }
};

struct Options {
  PatternSet set{50, 0.1, 2013, {"60x30", "60x10", "150x10", "300x10"}};
  // What the candidate changes; the rest of each robot's physics stays its own.
  std::string engine = "fast";
  std::uint32_t quickstep_iterations = PhysicsConfig{}.quickstep_iterations;
  std::uint32_t max_contacts_per_pair = PhysicsConfig{}.max_contacts_per_pair;
};

PhysicsConfig Candidate(PhysicsConfig physics, const Options& options) {
  physics.engine = EngineNamed(options.engine);
  physics.quickstep_iterations = options.quickstep_iterations;
  physics.max_contacts_per_pair = options.max_contacts_per_pair;
  return physics;
}

Evaluation Run(EvaluationRequest request, const PhysicsConfig& physics, std::uint32_t steps) {
  request.physics = physics;
  request.physics.steps = steps;
  return Evaluate(request);
}

// Each robot three ways: as given (the baseline), reseeded (the yardstick), the candidate.
Samples Collect(const std::vector<EvaluationRequest>& robots, const Options& options) {
  Samples samples;
  for (const EvaluationRequest& robot : robots) {
    const PhysicsConfig& baseline = robot.physics;
    PhysicsConfig yardstick = baseline;
    yardstick.ode_seed = baseline.ode_seed + 1;
    const PhysicsConfig candidate = Candidate(baseline, options);
    const std::uint32_t steps = baseline.steps;
    const Evaluation b = Run(robot, baseline, steps);
    const Evaluation c = Run(robot, candidate, steps);
    if ((b.status == EvaluationStatus::kFoldCollision) !=
        (c.status == EvaluationStatus::kFoldCollision)) {
      ++samples.verdicts_differ;
      continue;
    }
    if (b.status == EvaluationStatus::kFoldCollision) {
      ++samples.rejected;
      continue;
    }
    const Evaluation y = Run(robot, yardstick, steps);
    if (b.status != EvaluationStatus::kOk || c.status != EvaluationStatus::kOk ||
        y.status != EvaluationStatus::kOk) {
      ++samples.unstable;
      continue;
    }
    const Eigen::Vector3d early_b = Run(robot, baseline, kEarlySteps).end_com;
    const Eigen::Vector3d early_c = Run(robot, candidate, kEarlySteps).end_com;
    const Eigen::Vector3d early_y = Run(robot, yardstick, kEarlySteps).end_com;
    samples.baseline.push_back(b.fitness);
    samples.candidate.push_back(c.fitness);
    samples.yardstick.push_back(y.fitness);
    samples.early_candidate.push_back((early_c - early_b).norm());
    samples.early_yardstick.push_back((early_y - early_b).norm());
  }
  return samples;
}

// The random legal patterns of one layout, with the default physics.
std::vector<EvaluationRequest> RandomRobots(const BenchLayout& layout, const PatternSet& set) {
  Rng rng(set.seed);
  std::vector<EvaluationRequest> robots(static_cast<std::size_t>(set.patterns));
  for (EvaluationRequest& robot : robots) {
    robot.robot = RandomFoldPattern(rng, layout.segments, layout.spacing, set.fold_chance);
    robot.layout.segments = layout.segments;
    robot.layout.motor_spacing = layout.spacing;
  }
  return robots;
}

const char* Verdict(bool within) { return within ? "within" : "OUTSIDE"; }

void Print(const std::string& name, const Samples& s) {
  if (s.baseline.size() < 2) {
    std::printf("%-7s too few passing patterns (%zu)\n", name.c_str(), s.baseline.size());
    return;
  }
  const double rank_c = Spearman(s.baseline, s.candidate);
  const double rank_y = Spearman(s.baseline, s.yardstick);
  const double diff_c = MedianAbsDifference(s.baseline, s.candidate);
  const double diff_y = MedianAbsDifference(s.baseline, s.yardstick);
  const double mean_c = Mean(s.candidate) - Mean(s.baseline);
  const double mean_y = Mean(s.yardstick) - Mean(s.baseline);
  const double early_c = Median(s.early_candidate);
  const double early_y = Median(s.early_yardstick);
  const double tail_c = Quantile(s.early_candidate, 0.9);
  const double tail_y = Quantile(s.early_yardstick, 0.9);
  std::printf(
      "%-7s n=%3zu rejected %3d unstable %2d verdicts differ %d | baseline mean fitness %.3f\n"
      "        fitness: Spearman %.3f vs %.3f (%s: >= yardstick - 0.05) | median |d| %.3f vs %.3f "
      "= %.2fx (%s: <= 1.25x) | mean d %+.3f vs %+.3f (%s: <= max(2x, 0.1))\n"
      "        centre of mass after %u steps, m: median %.2e vs %.2e (%s: <= 0.1x) | 90th "
      "percentile %.2e vs %.2e (%s: <= 1.25x)\n",
      name.c_str(), s.baseline.size(), s.rejected, s.unstable, s.verdicts_differ, Mean(s.baseline),
      rank_c, rank_y, Verdict(rank_c >= rank_y - 0.05), diff_c, diff_y, diff_c / diff_y,
      Verdict(diff_c <= 1.25 * diff_y), mean_c, mean_y,
      Verdict(std::fabs(mean_c) <= std::max(2 * std::fabs(mean_y), 0.1)), kEarlySteps, early_c,
      early_y, Verdict(early_c <= 0.1 * early_y), tail_c, tail_y, Verdict(tail_c <= 1.25 * tail_y));
}

int Main(int argc, char** argv) {
  CLI::App app{
      "ribo-bench-agreement: how far a change of the simulation moves fitness, next to how far "
      "another ode_seed moves it (candidate vs yardstick, both against the default simulation)"};
  Options options;
  AddPatternSetOptions(app, options.set, "Random legal patterns per configuration");
  AddEngineOption(app, options.engine, "The candidate's engine: fast or reference");
  app.add_option("--quickstep-iterations", options.quickstep_iterations,
                 "The candidate's QuickStep iterations")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-contacts-per-pair", options.max_contacts_per_pair,
                 "The candidate's contact points per geom pair")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  std::vector<std::string> robots_files;
  app.add_option("--robots", robots_files,
                 "Robots evolution produced, recorded in files (ribo.v1.RecordedRobots; "
                 "bench/robots/ has some), each under its own physics, instead of random "
                 "patterns")
      ->type_name("FILE");
  CLI11_PARSE(app, argc, argv);
  std::printf(
      "candidate: engine %s, %u QuickStep iterations, %u contacts per pair; yardstick: "
      "the baseline with ode_seed + 1\n",
      options.engine.c_str(), options.quickstep_iterations, options.max_contacts_per_pair);
  // Named groups of robots: the layouts' random patterns, or the recorded robots by treatment
  // and generation.
  std::vector<std::pair<std::string, std::vector<EvaluationRequest>>> groups;
  if (robots_files.empty()) {
    const Result<std::vector<BenchLayout>> layouts = ParseLayouts(options.set.layouts);
    if (!layouts) {
      std::fprintf(stderr, "ribo-bench-agreement: %s\n", layouts.error().c_str());
      return 2;
    }
    for (const BenchLayout& layout : *layouts)
      groups.emplace_back(layout.name, RandomRobots(layout, options.set));
  } else {
    ::ribo::v1::RecordedRobots recorded;
    for (const std::string& file : robots_files) {
      if (Status read = ReadRecordedRobots(file, &recorded); !read) {
        std::fprintf(stderr, "ribo-bench-agreement: %s\n", read.error().c_str());
        return 2;
      }
    }
    for (const auto& robot : recorded.robots()) {
      Result<EvaluationRequest> request = RecordedRequest(robot);
      if (!request) {
        std::fprintf(stderr, "ribo-bench-agreement: %s\n", request.error().c_str());
        return 2;
      }
      const std::string name = robot.treatment() + " g" + std::to_string(robot.generation());
      if (groups.empty() || groups.back().first != name)
        groups.emplace_back(name, std::vector<EvaluationRequest>{});
      groups.back().second.push_back(std::move(request).value());
    }
  }
  Samples pooled;
  for (const auto& [name, robots] : groups) {
    const Samples samples = Collect(robots, options);
    Print(name, samples);
    std::fflush(stdout);  // Progress: one group can take minutes.
    pooled.Append(samples);
  }
  if (groups.size() > 1) Print("pooled", pooled);
  return 0;
}

}  // namespace
}  // namespace ribo

int main(int argc, char** argv) {
  return ribo::GuardedMain("ribo-bench-agreement", &ribo::Main, argc, argv);
}
