// Sweep files: parse with locations, merge defaults, validate, resolve.
#include "master/sweep/sweep_plan.h"

#include <google/protobuf/text_format.h>
#include <google/protobuf/util/message_differencer.h>

#include <algorithm>
#include <cstdio>
#include <set>

#include "common/proto/convert.h"
#include "common/proto/message_io.h"
#include "common/proto/text_locator.h"
#include "common/util/rng.h"
#include "master/neat/neat_proto.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using google::protobuf::TextFormat;

std::uint64_t Fnv1a(std::string_view text) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

// Finds where a field was written: in treatment `index` if it set it, else in the defaults, else
// the treatment itself; a top-level field (index -1) where the file set it.
class Locator {
 public:
  Locator(std::string_view source, const TextFormat::ParseInfoTree& tree)
      : source_(source), text_(source, pb::Sweep::descriptor(), tree) {}

  std::string At(int treatment, const char* field) const {
    if (treatment >= 0 && pb::Treatment::descriptor()->FindFieldByName(field)) {
      for (const auto& at :
           {text_.Exactly({{"treatment", treatment}, {field}}),
            text_.Exactly({{"defaults"}, {field}}), text_.Exactly({{"treatment", treatment}})}) {
        if (at) return *at;
      }
    }
    return text_.Exactly({{field}}).value_or(std::string(source_));
  }

 private:
  std::string_view source_;
  TextLocator text_;
};

}  // namespace

void ApplyDefaultsOfModel(std::uint32_t model, pb::SimulationSpec* simulation) {
  // Model 3 made OVERLAPS_UNPUSHED the default (docs/model.md "Collisions").
  if (model < 3 && !simulation->has_part_contacts()) simulation->set_part_contacts(pb::ALL_PARTS);
}

Status SameSweep(std::string_view text, std::string_view source, std::string_view held,
                 std::string_view held_source) {
  pb::Sweep wanted;
  pb::Sweep found;
  TextFormat::ParseInfoTree tree;
  if (Status parsed = ParseTextWithLocations(text, source, &wanted, &tree); !parsed)
    return parsed.failure();
  if (Status parsed = ParseTextWithLocations(held, held_source, &found, &tree); !parsed)
    return parsed.failure();
  std::string differences;
  google::protobuf::util::MessageDifferencer differencer;
  differencer.ReportDifferencesToString(&differences);
  if (differencer.Compare(found, wanted)) return Status::Ok();
  for (char& c : differences) c = c == '\n' ? ';' : c;
  if (differences.size() > 400) differences = differences.substr(0, 400) + " ...";
  return Error{std::string(held_source) + " is another sweep than " + std::string(source) + " (" +
               differences + "); resume it with `ribo-master resume`, or give another --out"};
}

Result<SweepPlan> ParseSweep(std::string_view text, std::string_view source, std::uint32_t model) {
  pb::Sweep sweep;
  TextFormat::ParseInfoTree tree;
  if (Status parsed = ParseTextWithLocations(text, source, &sweep, &tree); !parsed)
    return parsed.failure();
  const Locator where(source, tree);

  SweepPlan plan;
  plan.name = sweep.name();
  plan.base_seed = sweep.base_seed();
  plan.generations = sweep.generations();
  char id[17];
  std::snprintf(id, sizeof(id), "%016llx", static_cast<unsigned long long>(Fnv1a(text)));
  plan.sweep_id = id;
  if (plan.generations == 0)
    return Error{where.At(-1, "generations") + ": generations must be at least 1"};
  if (sweep.treatment_size() == 0)
    return Error{std::string(source) + ": the sweep has no treatment"};

  std::set<std::string> names;
  for (int i = 0; i < sweep.treatment_size(); ++i) {
    pb::Treatment treatment = sweep.defaults();
    treatment.clear_name();
    treatment.clear_runs();
    treatment.MergeFrom(sweep.treatment(i));
    TreatmentPlan t;
    t.name = sweep.treatment(i).name();
    const std::string label = "treatment \"" + t.name + "\"";
    if (!IsPlainName(t.name)) {
      return Error{where.At(i, "name") + ": treatment " + std::to_string(i + 1) + ": name \"" +
                   t.name + "\" must be letters, digits, '-', '_' or '.', not only dots"};
    }
    if (!names.insert(t.name).second) {
      return Error{where.At(i, "name") + ": " + label + " appears more than once"};
    }
    t.runs = sweep.treatment(i).has_runs() ? sweep.treatment(i).runs() : sweep.runs_per_treatment();
    if (t.runs == 0) return Error{where.At(i, "runs") + ": " + label + ": runs must be at least 1"};
    t.ribbon = treatment.ribbon();
    t.simulation = treatment.simulation();
    ApplyDefaultsOfModel(model, &t.simulation);
    t.model = model;

    Result<RibbonLayout> layout = LayoutFromProto(t.ribbon);
    if (!layout) return layout.failure().Within(where.At(i, "ribbon") + ": " + label + ": ");
    t.layout = *layout;
    Result<FoldingConfig> folding = FoldingFromProto(t.simulation);
    if (!folding) return folding.failure().Within(where.At(i, "simulation") + ": " + label + ": ");
    t.folding = *folding;
    Result<PhysicsConfig> physics = PhysicsFromProto(t.simulation);
    if (!physics) return physics.failure().Within(where.At(i, "simulation") + ": " + label + ": ");
    t.controller = physics->controller;
    Result<NeatConfig> neat = NeatConfigFromProto(treatment.neat());
    if (!neat) return neat.failure().Within(where.At(i, "neat") + ": " + label + ": ");
    t.neat = *neat;
    for (std::uint32_t r = 0; r < t.runs; ++r)
      plan.runs.push_back(RunId{static_cast<std::uint32_t>(i), r});
    plan.treatments.push_back(std::move(t));
  }
  return plan;
}

Result<std::string> WithGenerations(std::string_view text, std::string_view source,
                                    std::uint32_t generations) {
  pb::Sweep sweep;
  TextFormat::ParseInfoTree tree;
  if (Status parsed = ParseTextWithLocations(text, source, &sweep, &tree); !parsed)
    return parsed.failure();
  const std::string value = std::to_string(generations);
  std::string out(text);
  const auto location =
      tree.GetLocation(pb::Sweep::descriptor()->FindFieldByName("generations"), -1);
  if (location.line < 0) {
    if (!out.empty() && out.back() != '\n') out += '\n';
    return out + "generations: " + value + "\n";
  }
  std::size_t at = 0;  // The start of the field's line, then of its name.
  for (int line = 0; line < location.line; ++line) at = out.find('\n', at) + 1;
  at += static_cast<std::size_t>(location.column);
  const std::size_t digits = out.find_first_of("0123456789", out.find(':', at));
  if (digits == std::string::npos) return Error{std::string(source) + ": no generations value"};
  const std::size_t end = out.find_first_not_of("0123456789", digits);
  out.replace(digits, (end == std::string::npos ? out.size() : end) - digits, value);
  // The same sweep but for the one field, or the file is written in a way this does not read.
  pb::Sweep changed;
  TextFormat::ParseInfoTree unused;
  sweep.set_generations(generations);
  if (!ParseTextWithLocations(out, source, &changed, &unused).ok() ||
      changed.SerializeAsString() != sweep.SerializeAsString()) {
    return Error{std::string(source) + ":" + std::to_string(location.line + 1) +
                 ": cannot set generations here; write it as `generations: " + value + "`"};
  }
  return out;
}

std::uint64_t RunSeed(const SweepPlan& plan, const RunId& id) {
  return Rng::DeriveSeed(Rng::DeriveSeed(plan.base_seed, Fnv1a(plan.treatments[id.treatment].name)),
                         id.run);
}

std::string RunName(const SweepPlan& plan, const RunId& id) {
  char run[16];
  std::snprintf(run, sizeof(run), "run-%02u", id.run);
  return plan.treatments[id.treatment].name + "/" + run;
}

}  // namespace ribo
