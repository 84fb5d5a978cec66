#include "master/sweep/sweep_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/util/number_text.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;

// The best fitness a run reached, over its generations.
double FinalBest(const pb::RunCheckpoint& run) {
  double best = 0.0;
  for (const pb::GenerationRecord& g : run.generations()) best = std::max(best, g.best_fitness());
  return best;
}

// Whether the fold check rejected every robot of every generation of the run.
bool AllRejected(const pb::RunCheckpoint& run) {
  return std::ranges::all_of(run.generations(), [](const pb::GenerationRecord& g) {
    return g.fold_collision_share() >= 1.0;
  });
}

}  // namespace

std::vector<std::string> SummaryLines(
    const SweepPlan& plan, const std::map<std::uint32_t, pb::RunCheckpoint>& checkpoints) {
  std::vector<std::vector<const pb::RunCheckpoint*>> runs(plan.treatments.size());
  for (std::uint32_t index = 0; index < plan.runs.size(); ++index) {
    const auto it = checkpoints.find(index);
    if (it != checkpoints.end() && !it->second.generations().empty()) {
      runs[plan.runs[index].treatment].push_back(&it->second);
    }
  }
  std::vector<std::string> lines;
  for (std::size_t t = 0; t < plan.treatments.size(); ++t) {
    const std::string& name = plan.treatments[t].name;
    if (runs[t].empty()) {
      lines.push_back(name + ": no run started");
      continue;
    }
    std::vector<double> best;
    std::size_t rejected = 0;
    std::size_t still = 0;
    for (const pb::RunCheckpoint* run : runs[t]) {
      best.push_back(FinalBest(*run));
      if (best.back() > 0.0) continue;
      ++(AllRejected(*run) ? rejected : still);
    }
    double mean = 0.0;
    for (const double b : best) mean += b / static_cast<double>(best.size());
    double squares = 0.0;
    for (const double b : best) squares += (b - mean) * (b - mean);
    const double sd =
        best.size() < 2 ? 0.0 : std::sqrt(squares / static_cast<double>(best.size() - 1));
    std::string line = name + ": final best " + Fixed(mean, 2) + " m (sd " + Fixed(sd, 2) +
                       ") over " + Count(best.size(), "run");
    const std::size_t zeros = rejected + still;
    if (zeros > 0) {
      line += zeros == best.size() ? "; every run ended at 0: "
                                   : "; " + Count(zeros, "run") + " ended at 0: ";
      std::string why;
      if (rejected > 0) {
        why += Count(rejected, "run") +
               " found no robot the fold check lets through (parts two motors apart overlap, "
               "docs/model.md \"Collisions\")";
      }
      if (still > 0) {
        why += (why.empty() ? "" : "; ") + Count(still, "run") +
               " had robots the fold check let through, but none scored above 0";
      }
      line += why;
    }
    lines.push_back(std::move(line));
  }
  return lines;
}

}  // namespace ribo
