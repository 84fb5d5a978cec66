// Progress of a sweep from its checkpoints.
#include "master/sweep/sweep_progress.h"

#include <algorithm>
#include <cstdio>

namespace ribo {

namespace pb = ::ribo::v1;

std::vector<TreatmentProgress> SweepProgress(
    const SweepPlan& plan, const std::map<std::uint32_t, pb::RunCheckpoint>& checkpoints) {
  std::vector<TreatmentProgress> progress(plan.treatments.size() + 1);
  for (std::size_t t = 0; t < plan.treatments.size(); ++t) {
    progress[t].name = plan.treatments[t].name;
    progress[t].runs = plan.treatments[t].runs;
    progress[t].run_generations = std::uint64_t{plan.treatments[t].runs} * plan.generations;
  }
  for (const auto& [index, checkpoint] : checkpoints) {
    if (index >= plan.runs.size()) continue;
    TreatmentProgress& treatment = progress[plan.runs[index].treatment];
    const auto done = std::min<std::uint64_t>(
        static_cast<std::uint64_t>(checkpoint.generations_size()), plan.generations);
    ++treatment.runs_started;
    treatment.run_generations_done += done;
    if (done == plan.generations) ++treatment.runs_finished;
  }
  TreatmentProgress& all = progress.back();
  all.name = "all";
  for (std::size_t t = 0; t + 1 < progress.size(); ++t) {
    all.runs += progress[t].runs;
    all.runs_started += progress[t].runs_started;
    all.runs_finished += progress[t].runs_finished;
    all.run_generations_done += progress[t].run_generations_done;
    all.run_generations += progress[t].run_generations;
  }
  return progress;
}

std::string ProgressTable(const std::vector<TreatmentProgress>& progress) {
  std::size_t width = std::string("treatment").size();
  for (const TreatmentProgress& t : progress) width = std::max(width, t.name.size());
  const auto name = [width](const std::string& s) {
    return s + std::string(width - s.size(), ' ');
  };
  std::string table = name("treatment");
  char numbers[160];
  std::snprintf(numbers, sizeof numbers, " %6s %8s %9s %21s %7s\n", "runs", "started", "finished",
                "run-generations", "done");
  table += numbers;
  for (const TreatmentProgress& t : progress) {
    const double share = t.run_generations == 0
                             ? 100.0
                             : 100.0 * static_cast<double>(t.run_generations_done) /
                                   static_cast<double>(t.run_generations);
    const std::string generations =
        std::to_string(t.run_generations_done) + " / " + std::to_string(t.run_generations);
    std::snprintf(numbers, sizeof numbers, " %6u %8u %9u %21s %6.1f%%\n", t.runs, t.runs_started,
                  t.runs_finished, generations.c_str(), share);
    table += name(t.name) + numbers;
  }
  return table;
}

}  // namespace ribo
