// The physics checks of a sweep, as pure code (docs/results.md, "Robots that walk by their
// motors"): every run's best robot evaluated again as evolved, with its motors held, and under
// other solver seeds, each under the treatment's model with the settings asked for merged in;
// then the answers as rows of a CSV. No sockets, files or clocks.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/util/result.h"
#include "master/sweep/sweep_plan.h"
#include "ribo/v1/ribo.pb.h"
#include "ribo/v1/sweep.pb.h"

namespace ribo {

struct RescoreOptions {
  // Set fields replace the treatment's (a partial SimulationSpec, as the command line gives).
  ::ribo::v1::SimulationSpec settings;
  std::uint32_t seeds = 4;  // Other solver seeds: ode_seed + 1, ..., ode_seed + seeds.
};

// One check of one run's best robot.
struct RescoreJob {
  std::uint32_t treatment = 0;  // Index in the plan.
  std::uint32_t run = 0;        // Index within the treatment.
  std::string check;            // "as-evolved", "motors-held", "seed-N".
  std::uint32_t ode_seed = 0;
  std::uint32_t generations = 0;  // The run's generations done when it was read.
  bool finished = false;
  std::string pattern;               // The fold pattern, decoded here as a worker does.
  RibbonLayout layout;               // The treatment's ribbon.
  double instability_limit_m = 0.0;  // Of the simulation asked for.
  std::uint32_t start_overlaps = 0;  // Segment pairs of different parts inside each other.
  ::ribo::v1::EvaluationJob job;     // Keyed by its index among the jobs (key.run).
};

inline constexpr std::uint32_t kMaxRescoreSeeds = 64;

// The jobs for every run with a checkpoint and a best genome, in the plan's order of runs, then
// as-evolved, motors-held and the seeds. Fails on settings the model refuses, naming them.
Result<std::vector<RescoreJob>> PlanRescore(
    const SweepPlan& plan, const std::map<std::uint32_t, ::ribo::v1::RunCheckpoint>& checkpoints,
    const RescoreOptions& options);

// Why `result` cannot be the answer to `job` (ImplausibleResult, with the fold pattern decoded
// here); empty when it could be.
std::string RescoreFault(const RescoreJob& job, const ::ribo::v1::EvaluationResult& result);

// The CSV: a header, then a row a job with its result (results by job index).
std::string RescoreCsv(const SweepPlan& plan, const std::vector<RescoreJob>& jobs,
                       const std::vector<::ribo::v1::EvaluationResult>& results);

}  // namespace ribo
