// SweepPlan: a sweep file read, merged with its defaults, validated and resolved into the
// settings each run needs. Errors name the file, line and field.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/ribbon/ribbon_config.h"
#include "common/sim/motor_drive.h"
#include "common/util/result.h"
#include "master/neat/neat_config.h"
#include "ribo/v1/sweep.pb.h"

namespace ribo {

struct TreatmentPlan {
  std::string name;
  ::ribo::v1::RibbonSpec ribbon;          // Effective: defaults merged, as sent in jobs.
  ::ribo::v1::SimulationSpec simulation;  // Effective, as sent in jobs.
  RibbonLayout layout;
  FoldingConfig folding;
  Controller controller = Controller::kAntiphase;  // Sets the CPPN's outputs (decode.h).
  NeatConfig neat;
  std::uint32_t runs = 0;
  // The model version the sweep was begun under: `simulation` has that model's defaults.
  std::uint32_t model = ::ribo::v1::MODEL_VERSION_CURRENT;
};

// Names one run of a sweep: its treatment and its index there.
struct RunId {
  std::uint32_t treatment = 0;
  std::uint32_t run = 0;

  auto operator<=>(const RunId&) const = default;
};

struct SweepPlan {
  std::string name;
  std::uint64_t base_seed = 1;
  std::uint32_t generations = 500;
  std::vector<TreatmentPlan> treatments;
  std::vector<RunId> runs;  // Every run, treatment by treatment; a run's index here is its key.
  std::string sweep_id;     // Identifies the sweep on the wire: a hash of the sweep file.
};

// Sets, where `simulation` leaves them unset, the fields whose default has changed since
// `model`: their values under that model (CHANGELOG.md says when each changed).
void ApplyDefaultsOfModel(std::uint32_t model, ::ribo::v1::SimulationSpec* simulation);

// Parses and checks a sweep in protobuf text format; `source` names it in errors. `model` is the
// model version the sweep was begun under (SweepDir::Model): a field the file leaves unset means
// that model's default, so a sweep keeps its results under a later build. A new sweep is of
// this build's model.
Result<SweepPlan> ParseSweep(std::string_view text, std::string_view source,
                             std::uint32_t model = ::ribo::v1::MODEL_VERSION_CURRENT);

// Ok when two sweep files state the same sweep, comments and layout aside; otherwise an error
// naming `held_source` and the fields that differ. For `ribo-master run --resume-if-exists`.
Status SameSweep(std::string_view text, std::string_view source, std::string_view held,
                 std::string_view held_source);

// The sweep file's text with its top-level `generations` set to `generations`: the value on
// the field's line replaced, every other byte (comments included) kept; appended where the file
// leaves the field at its default. For extending a sweep (`ribo-master resume --generations`).
Result<std::string> WithGenerations(std::string_view text, std::string_view source,
                                    std::uint32_t generations);

// The seed of a run: derived from the base seed, the treatment's name and the run's index, so
// adding or reordering treatments leaves the other runs unchanged.
std::uint64_t RunSeed(const SweepPlan& plan, const RunId& id);

// "60x10/run-03", for logs and file names.
std::string RunName(const SweepPlan& plan, const RunId& id);

}  // namespace ribo
