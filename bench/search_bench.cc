// What each search mode costs the master per run-generation: the outcomes' assessment (the fold
// pattern folded again, the overlap share, the descriptors) and the generation's close (novelty
// against the archive, the grid, breeding), evaluation excluded. The robots are designed and
// checked by the fold rule as a worker would; the designs that pass score their reach, a stand-in
// for a walk that keeps the runs moving.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "common/cli/guarded_main.h"
#include "common/ribbon/fold_collision.h"
#include "common/ribbon/geometry.h"
#include "master/sweep/cache_key.h"
#include "master/sweep/run_driver.h"
#include "master/sweep/sweep_plan.h"

namespace {

namespace pb = ::ribo::v1;

// The job's outcome without a simulation: rejected by the fold check, or a design whose reach
// along x stands in for its walk.
ribo::JobOutcome Outcome(const ribo::Genome& genome, const ribo::TreatmentPlan& treatment) {
  const ribo::Result<std::string> key = ribo::CacheKeyOfGenome(genome, treatment);
  ribo::JobOutcome outcome{pb::INVALID_INPUT, 0.0, 0, 0, ""};
  if (!key) return outcome;
  outcome.fold_pattern = ribo::PatternOfKey(*key);
  const auto pattern =
      ribo::ParseFoldPattern(outcome.fold_pattern, treatment.layout.motor_spacing).value();
  const ribo::FoldedRibbon ribbon =
      ribo::FoldRibbon(pattern, treatment.layout.motor_spacing, treatment.folding);
  outcome.segments = static_cast<std::uint32_t>(pattern.size());
  outcome.motors = ribo::MotorCount(outcome.segments, treatment.layout.motor_spacing);
  if (ribo::FindFoldCollision(ribbon, treatment.folding.overlap_tolerance_m)) {
    outcome.status = pb::FOLD_COLLISION;
    return outcome;
  }
  outcome.status = pb::OK;
  outcome.fitness = std::max(0.0, ribbon.segments.back().center.x()) / 10.0;
  outcome.displacement = {outcome.fitness, 0.0};
  return outcome;
}

struct Figures {
  double report_us = 0.0;  // Per run-generation: recording the outcomes (assessments included).
  double close_us = 0.0;   // Closing the generation: selection and breeding.
  double valid_share = 0.0;
};

Figures Measure(const ribo::TreatmentPlan& treatment, std::uint32_t generations,
                std::uint64_t seed) {
  ribo::RunDriver run = ribo::RunDriver::Start(treatment, generations, seed).value();
  Figures figures;
  double valid = 0.0;
  double robots = 0.0;
  for (std::uint32_t g = 0; g < generations; ++g) {
    const std::vector<ribo::Job> jobs = run.TakeJobs();
    std::vector<ribo::JobOutcome> outcomes;
    for (const ribo::Job& job : jobs) outcomes.push_back(Outcome(*job.genome, treatment));
    for (const ribo::JobOutcome& outcome : outcomes) valid += outcome.status == pb::OK ? 1 : 0;
    robots += static_cast<double>(outcomes.size());
    // All but the last result, then the last one, which closes the generation.
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i + 1 < jobs.size(); ++i) (void)run.Report(jobs[i].key, outcomes[i]);
    const auto reported = std::chrono::steady_clock::now();
    (void)run.Report(jobs.back().key, outcomes.back()).value();
    const auto closed = std::chrono::steady_clock::now();
    figures.report_us += std::chrono::duration<double, std::micro>(reported - start).count();
    figures.close_us += std::chrono::duration<double, std::micro>(closed - reported).count();
  }
  figures.report_us /= generations;
  figures.close_us /= generations;
  figures.valid_share = valid / robots;
  return figures;
}

int Main(int argc, char** argv) {
  CLI::App app{
      "ribo-bench-search: the master's cost per run-generation under each search mode, "
      "evaluation excluded"};
  std::uint32_t segments = 300;
  std::uint32_t spacing = 10;
  std::uint32_t generations = 30;
  std::uint64_t seed = 1;
  app.add_option("--segments", segments, "Ribbon length")->capture_default_str();
  app.add_option("--spacing", spacing, "Segments per motor")->capture_default_str();
  app.add_option("--generations", generations, "Generations per mode")->capture_default_str();
  app.add_option("--seed", seed, "Seed of the runs")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (generations == 0) {
    std::fprintf(stderr, "ribo-bench-search: --generations must be at least 1\n");
    return 2;
  }
  const std::string ribbon = "ribbon { segments: " + std::to_string(segments) +
                             " motor_spacing: " + std::to_string(spacing) + " }";
  const std::string sweep =
      "treatment { name: \"objective\" " + ribbon + " }\n" + "treatment { name: \"graded\" " +
      ribbon + " neat { graded_rejection: true } }\n" + "treatment { name: \"novelty\" " + ribbon +
      " neat { search: NOVELTY } }\n" + "treatment { name: \"map-elites\" " + ribbon +
      " neat { search: MAP_ELITES } }\n";
  const ribo::Result<ribo::SweepPlan> plan = ribo::ParseSweep(sweep, "ribo-bench-search");
  if (!plan) {
    std::fprintf(stderr, "ribo-bench-search: %s\n", plan.error().c_str());
    return 2;
  }
  std::printf("%u segments, a motor every %u, population 100, %u generations\n", segments, spacing,
              generations);
  std::printf("%-11s %18s %18s %14s %14s\n", "search", "report us/gen", "close us/gen",
              "total us/gen", "valid designs");
  for (const ribo::TreatmentPlan& treatment : plan->treatments) {
    const Figures f = Measure(treatment, generations, seed);
    std::printf("%-11s %18.0f %18.0f %14.0f %13.1f%%\n", treatment.name.c_str(), f.report_us,
                f.close_us, f.report_us + f.close_us, 100 * f.valid_share);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return ribo::GuardedMain("ribo-bench-search", &Main, argc, argv);
}
