// Evaluate: the whole evaluation of one robot as a pure function: decode the CPPN (or take a
// given fold pattern), fold the ribbon, apply the folding collision rule, simulate, score.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>

#include "common/cppn/genome.h"
#include "common/ribbon/fold_collision.h"
#include "common/ribbon/fold_pattern.h"
#include "common/ribbon/ribbon_config.h"
#include "common/ribbon/self_avoiding.h"
#include "common/sim/physics_config.h"
#include "common/util/result.h"
#include "worker/sim/simulate.h"

namespace ribo {

struct EvaluationRequest {
  std::variant<Genome, FoldPattern> robot;  // A CPPN to decode, or the folds themselves.
  RibbonLayout layout;
  FoldingConfig folding;
  PhysicsConfig physics;
};

enum class EvaluationStatus : std::uint8_t {
  kOk,
  kFoldCollision,  // Fitness 0; `collision` holds the first offending pair.
  kUnstable,       // Fitness 0.
  kInvalidInput,   // Fitness 0; `reason` says what was wrong.
  kAbandoned,      // The PhaseObserver stopped the simulation: no result to report.
};

struct Evaluation {
  EvaluationStatus status = EvaluationStatus::kOk;
  std::string reason;  // For kInvalidInput (and a short note for the other failures).
  double fitness = 0.0;
  std::uint32_t segments = 0;
  std::uint32_t motors = 0;
  FoldPattern pattern;
  Eigen::Vector3d start_com{0, 0, 0};
  Eigen::Vector3d end_com{0, 0, 0};
  std::uint32_t steps_simulated = 0;
  std::optional<SegmentPair> collision;
  std::uint64_t scenery_contacts = 0;  // Contact joints over all steps (SimulationOutcome).
  std::uint64_t part_contacts = 0;
};

// Expected failures are statuses, never exceptions. Deterministic: the same request gives the
// same Evaluation bit for bit. One evaluation at a time per process (see simulate.h).
// `observer`, if given, may stop the simulation (kAbandoned); one that lets it run to the end
// changes nothing. `steps`, if given, watches the simulation; for a robot the fold check
// rejects it sees the start pose only (step 0), and for invalid input nothing.
Evaluation Evaluate(const EvaluationRequest& request, PhaseObserver* observer = nullptr,
                    StepObserver* steps = nullptr);

// A robot as the printer and the simulation take it: its folds and how each motor is driven.
struct ResolvedRobot {
  FoldPattern pattern;
  std::vector<MotorDrive> drives;  // One per motor.
};

// The robot a request describes: the CPPN decoded for its layout and controller, or the given
// pattern checked against the layout (with the paper's gait; the co-evolved controller needs a
// genome). Fails with the reason on invalid input of any kind. `fallbacks`, if given, receives
// where self-avoiding folding did not take the first choice.
Result<ResolvedRobot> ResolveRobot(const EvaluationRequest& request,
                                   std::vector<Fallback>* fallbacks = nullptr);

// Why a fold pattern cannot be used on this layout (wrong length, a fold at position 0 or at a
// motor boundary), or nothing.
Status CheckPatternFits(const FoldPattern& pattern, const RibbonLayout& layout);

}  // namespace ribo
