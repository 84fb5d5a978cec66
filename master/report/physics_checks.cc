// Rescore CSVs into the report.
#include "master/report/physics_checks.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <vector>

#include "master/report/report_data.h"
#include "master/report/statistics.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;

// The columns a rescore writes (rescore_plan.h), by the names this reads.
constexpr const char* kHeader =
    "treatment,run,check,ode_seed,generations,finished,status,fitness,travel_m,start_overlaps,"
    "segments,motors";

std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (std::size_t comma; (comma = line.find(',', start)) != std::string_view::npos;) {
    fields.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
  fields.push_back(line.substr(start));
  return fields;
}

bool ParseNumber(std::string_view text, double* value) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return error == std::errc() && end == text.data() + text.size() && std::isfinite(*value);
}

// What one run's rows say.
struct RunChecks {
  std::vector<double> seeds;  // As evolved first, then the other seeds' fitness.
  double held_travel = 0.0;
  double overlaps = 0.0;
};

}  // namespace

Status AddPhysicsCheck(const std::string& name, std::string_view csv, std::string_view source,
                       const std::string& settings, pb::Report* report,
                       const std::string& treatment_prefix) {
  const std::string where(source);
  std::size_t line_start = 0;
  int line_number = 0;
  // By treatment, then run, in the order of the report's treatments.
  std::map<std::string, std::map<std::uint32_t, RunChecks>> checks;
  std::uint32_t seeds = 0;
  while (line_start < csv.size()) {
    std::size_t end = csv.find('\n', line_start);
    if (end == std::string_view::npos) end = csv.size();
    const std::string_view line = csv.substr(line_start, end - line_start);
    line_start = end + 1;
    ++line_number;
    const std::string at = where + ":" + std::to_string(line_number) + ": ";
    if (line_number == 1) {
      if (line != kHeader) return Error{at + "not a rescore's CSV (its header differs)"};
      continue;
    }
    if (line.empty()) continue;
    const std::vector<std::string_view> f = Split(line);
    if (f.size() != 12) return Error{at + "expected 12 fields, found " + std::to_string(f.size())};
    double run = 0;
    double fitness = 0;
    double travel = 0;
    double overlaps = 0;
    if (!ParseNumber(f[1], &run) || run < 0 || run != std::floor(run) ||
        !ParseNumber(f[7], &fitness) || !ParseNumber(f[8], &travel) ||
        !ParseNumber(f[9], &overlaps)) {
      return Error{at + "a number does not parse"};
    }
    const std::string treatment = treatment_prefix + std::string(f[0]);
    if (!FindTreatment(*report, treatment)) {
      return Error{at + "treatment " + treatment + " is not in the sweep"};
    }
    RunChecks& r = checks[treatment][static_cast<std::uint32_t>(run)];
    const std::string_view check = f[2];
    r.overlaps = overlaps;
    if (check == "as-evolved") {
      r.seeds.insert(r.seeds.begin(), fitness);
    } else if (check == "motors-held") {
      r.held_travel = travel;
    } else if (check.substr(0, 5) == "seed-") {
      r.seeds.push_back(fitness);
      seeds = std::max(seeds, static_cast<std::uint32_t>(r.seeds.size()) - 1);
    } else {
      return Error{at + "unknown check \"" + std::string(check) + "\""};
    }
  }

  pb::PhysicsCheck* physics = nullptr;
  for (pb::PhysicsCheck& check : *report->mutable_physics_checks()) {
    if (check.name() == name) physics = &check;
  }
  if (physics && physics->settings() != settings) {
    return Error{where + ": the rescore \"" + name + "\" of another sweep has other settings (" +
                 (physics->settings().empty() ? "none" : physics->settings()) +
                 "); rename one of them"};
  }
  if (!physics) {
    physics = report->add_physics_checks();
    physics->set_name(name);
    physics->set_settings(settings);
  }
  physics->set_seeds(std::max(physics->seeds(), seeds));
  for (pb::TreatmentResult& t : *report->mutable_treatments()) {
    const auto found = checks.find(t.name());
    if (found == checks.end()) continue;
    std::vector<double> as_evolved;
    std::vector<double> means;
    std::vector<double> sds;
    std::vector<double> held;
    std::vector<double> overlaps;
    std::uint32_t held_over_1m = 0;
    for (pb::RunResult& run : *t.mutable_runs()) {
      const auto r = found->second.find(run.run());
      if (r == found->second.end() || r->second.seeds.empty()) continue;
      const SampleSummary over_seeds = Summarize(r->second.seeds);
      pb::RescoredRun* rescored = run.add_rescored();
      rescored->set_name(name);
      rescored->set_as_evolved(r->second.seeds.front());
      rescored->set_mean_over_seeds(over_seeds.mean);
      rescored->set_sd_over_seeds(over_seeds.sd);
      rescored->set_motors_held_travel(r->second.held_travel);
      rescored->set_start_overlaps(static_cast<std::uint32_t>(r->second.overlaps));
      as_evolved.push_back(rescored->as_evolved());
      means.push_back(over_seeds.mean);
      sds.push_back(over_seeds.sd);
      held.push_back(r->second.held_travel);
      overlaps.push_back(r->second.overlaps);
      held_over_1m += r->second.held_travel > 1.0 ? 1 : 0;
    }
    if (as_evolved.empty()) continue;
    pb::PhysicsCheckTreatment* summary = physics->add_treatments();
    summary->set_treatment(t.name());
    summary->set_runs(static_cast<std::uint32_t>(as_evolved.size()));
    SummaryToProto(Summarize(as_evolved), summary->mutable_as_evolved());
    SummaryToProto(Summarize(means), summary->mutable_mean_over_seeds());
    SummaryToProto(Summarize(sds), summary->mutable_sd_over_seeds());
    SummaryToProto(Summarize(held), summary->mutable_motors_held_travel());
    SummaryToProto(Summarize(overlaps), summary->mutable_start_overlaps());
    summary->set_runs_held_over_1m(held_over_1m);
  }
  return Status::Ok();
}

}  // namespace ribo
