// ribo-bench-agreement: how far a change of the simulation moves the results, measured against
// the model's own arbitrariness. The baseline is the default simulation; the yardstick is the
// baseline again with another ode_seed (which only reorders QuickStep's constraints, an equally
// valid simulation of the same robot); the candidate is the baseline with the changes given on
// the command line (engine, solver iterations, contact points). It prints, per configuration and
// pooled, the measures and bounds of tests/worker/engine_comparison_test.cc for the candidate
// and the yardstick. A figure printer: it asserts nothing.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/cli/guarded_main.h"
#include "common/util/rng.h"
#include "common/util/sample_statistics.h"
#include "worker/bench/pattern_set.h"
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
  PhysicsConfig candidate;
};

Evaluation Run(const FoldPattern& pattern, std::uint32_t segments, std::uint32_t spacing,
               const PhysicsConfig& physics, std::uint32_t steps) {
  EvaluationRequest request;
  request.robot = pattern;
  request.layout.segments = segments;
  request.layout.motor_spacing = spacing;
  request.physics = physics;
  request.physics.steps = steps;
  return Evaluate(request);
}

Samples Collect(std::uint32_t segments, std::uint32_t spacing, const Options& options) {
  Rng rng(options.set.seed);
  const PhysicsConfig baseline;
  PhysicsConfig yardstick;
  yardstick.ode_seed = baseline.ode_seed + 1;
  Samples samples;
  for (int i = 0; i < options.set.patterns; ++i) {
    const FoldPattern pattern = RandomFoldPattern(rng, segments, spacing, options.set.fold_chance);
    const std::uint32_t steps = baseline.steps;
    const Evaluation b = Run(pattern, segments, spacing, baseline, steps);
    const Evaluation c = Run(pattern, segments, spacing, options.candidate, steps);
    if ((b.status == EvaluationStatus::kFoldCollision) !=
        (c.status == EvaluationStatus::kFoldCollision)) {
      ++samples.verdicts_differ;
      continue;
    }
    if (b.status == EvaluationStatus::kFoldCollision) {
      ++samples.rejected;
      continue;
    }
    const Evaluation y = Run(pattern, segments, spacing, yardstick, steps);
    if (b.status != EvaluationStatus::kOk || c.status != EvaluationStatus::kOk ||
        y.status != EvaluationStatus::kOk) {
      ++samples.unstable;
      continue;
    }
    const Eigen::Vector3d early_b = Run(pattern, segments, spacing, baseline, kEarlySteps).end_com;
    const Eigen::Vector3d early_c =
        Run(pattern, segments, spacing, options.candidate, kEarlySteps).end_com;
    const Eigen::Vector3d early_y = Run(pattern, segments, spacing, yardstick, kEarlySteps).end_com;
    samples.baseline.push_back(b.fitness);
    samples.candidate.push_back(c.fitness);
    samples.yardstick.push_back(y.fitness);
    samples.early_candidate.push_back((early_c - early_b).norm());
    samples.early_yardstick.push_back((early_y - early_b).norm());
  }
  return samples;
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
      "%-7s n=%3zu rejected %3d unstable %2d verdicts differ %d\n"
      "        fitness: Spearman %.3f vs %.3f (%s: >= yardstick - 0.05) | median |d| %.3f vs %.3f "
      "= %.2fx (%s: <= 1.25x) | mean d %+.3f vs %+.3f (%s: <= max(2x, 0.1))\n"
      "        centre of mass after %u steps, m: median %.2e vs %.2e (%s: <= 0.1x) | 90th "
      "percentile %.2e vs %.2e (%s: <= 1.25x)\n",
      name.c_str(), s.baseline.size(), s.rejected, s.unstable, s.verdicts_differ, rank_c, rank_y,
      Verdict(rank_c >= rank_y - 0.05), diff_c, diff_y, diff_c / diff_y,
      Verdict(diff_c <= 1.25 * diff_y), mean_c, mean_y,
      Verdict(std::fabs(mean_c) <= std::max(2 * std::fabs(mean_y), 0.1)), kEarlySteps, early_c,
      early_y, Verdict(early_c <= 0.1 * early_y), tail_c, tail_y, Verdict(tail_c <= 1.25 * tail_y));
}

int Main(int argc, char** argv) {
  CLI::App app{
      "ribo-bench-agreement: how far a change of the simulation moves fitness, next to how far "
      "another ode_seed moves it (candidate vs yardstick, both against the default simulation)"};
  Options options;
  std::string engine = "fast";
  AddPatternSetOptions(app, options.set, "Random legal patterns per configuration");
  AddEngineOption(app, engine, "The candidate's engine: fast or reference");
  app.add_option("--quickstep-iterations", options.candidate.quickstep_iterations,
                 "The candidate's QuickStep iterations")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-contacts-per-pair", options.candidate.max_contacts_per_pair,
                 "The candidate's contact points per geom pair")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  const Result<std::vector<BenchLayout>> layouts = ParseLayouts(options.set.layouts);
  if (!layouts) {
    std::fprintf(stderr, "ribo-bench-agreement: %s\n", layouts.error().c_str());
    return 2;
  }
  options.candidate.engine = EngineNamed(engine);
  std::printf(
      "candidate: engine %s, %u QuickStep iterations, %u contacts per pair; yardstick: "
      "the default with ode_seed %u\n",
      engine.c_str(), options.candidate.quickstep_iterations,
      options.candidate.max_contacts_per_pair, PhysicsConfig{}.ode_seed + 1);
  Samples pooled;
  for (const BenchLayout& layout : *layouts) {
    const Samples samples = Collect(layout.segments, layout.spacing, options);
    Print(layout.name, samples);
    std::fflush(stdout);  // Progress: one configuration can take minutes.
    pooled.Append(samples);
  }
  if (layouts->size() > 1) Print("pooled", pooled);
  return 0;
}

}  // namespace
}  // namespace ribo

int main(int argc, char** argv) {
  return ribo::GuardedMain("ribo-bench-agreement", &ribo::Main, argc, argv);
}
