// RunDriver: one run of a sweep. Wraps the NEAT state machine with what the ribbon domain adds:
// the outcome of every robot (status, length), per-generation records, the best robot so far,
// and checkpoints. Pure: no I/O, no clock.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "common/util/result.h"
#include "master/neat/neat.h"
#include "master/sweep/sweep_plan.h"
#include "ribo/v1/sweep.pb.h"

namespace ribo {

// What the master keeps of one evaluation.
struct JobOutcome {
  ::ribo::v1::EvaluationStatus status = ::ribo::v1::OK;
  double fitness = 0.0;  // The task's score (eq. (1) by default) for OK; 0 otherwise.
  std::uint32_t segments = 0;
  std::uint32_t motors = 0;
  std::string fold_pattern;
  // The centre of mass's horizontal displacement over the walk (x, y) for OK; 0 otherwise. m.
  std::array<double, 2> displacement{};

  bool operator==(const JobOutcome&) const = default;
};

class RunDriver {
 public:
  // A new run of `treatment` with the ribbon seed CPPN.
  static Result<RunDriver> Start(const TreatmentPlan& treatment, std::uint32_t generations,
                                 std::uint64_t seed);
  // A run continued from its checkpoint.
  static Result<RunDriver> Restore(const TreatmentPlan& treatment, std::uint32_t generations,
                                   const ::ribo::v1::RunCheckpoint& checkpoint);

  // The jobs of the current generation not handed out before; each job is handed out once.
  std::vector<Job> TakeJobs();

  // Records an outcome of the current generation. Returns true when it completed the
  // generation, which is then recorded and the next one bred. Outcomes for other generations
  // or for jobs already answered change nothing (false).
  Result<bool> Report(const JobKey& key, const JobOutcome& outcome);

  // Takes back the outcomes of these individuals of the current generation; returns their jobs,
  // to hand out again. Individuals without an outcome are left alone.
  std::vector<Job> Retract(const std::vector<std::uint32_t>& individuals);

  bool finished() const { return finished_; }
  std::uint32_t generation() const { return neat_.generation(); }
  const std::vector<::ribo::v1::GenerationRecord>& records() const { return records_; }
  double best_fitness() const { return best_.has_value() ? best_fitness_ : 0.0; }

  // Everything needed to continue the run, written into `out` (which may live on an arena).
  void Checkpoint(const std::string& treatment, std::uint32_t run,
                  ::ribo::v1::RunCheckpoint* out) const;

 private:
  RunDriver(Neat neat, const TreatmentPlan& treatment, std::uint32_t generations,
            std::uint64_t seed);
  void BeginGeneration();
  Status CompleteGeneration();

  Neat neat_;
  RibbonLayout layout_;  // The treatment's, to fold outcomes' patterns for their assessment.
  FoldingConfig folding_;
  std::uint32_t generations_;
  std::uint64_t seed_;
  bool finished_ = false;
  bool handed_out_ = false;
  std::vector<std::optional<JobOutcome>> outcomes_;  // Of the current generation.
  std::vector<::ribo::v1::GenerationRecord> records_;
  std::optional<Genome> best_;
  double best_fitness_ = 0.0;
  JobOutcome best_outcome_;
};

}  // namespace ribo
