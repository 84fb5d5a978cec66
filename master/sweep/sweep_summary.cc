#include "master/sweep/sweep_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/util/number_text.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;

// Whether the fold check rejected every robot of every generation of the run.
bool AllRejected(const pb::RunCheckpoint& run) {
  return std::ranges::all_of(run.generations(), [](const pb::GenerationRecord& g) {
    return g.fold_collision_share() >= 1.0;
  });
}

}  // namespace

std::vector<SummaryRow> SummaryRows(const SweepPlan& plan,
                                    const std::vector<std::optional<double>>& final_best) {
  std::vector<SummaryRow> rows;
  for (std::uint32_t t = 0; t < plan.treatments.size(); ++t) {
    std::vector<double> best;
    for (std::uint32_t run = 0; run < plan.runs.size(); ++run) {
      if (plan.runs[run].treatment == t && final_best[run]) best.push_back(*final_best[run]);
    }
    double mean = 0;
    for (double b : best) mean += b;
    mean = best.empty() ? 0 : mean / static_cast<double>(best.size());
    double var = 0;
    for (double b : best) var += (b - mean) * (b - mean);
    const double sd = best.size() > 1 ? std::sqrt(var / static_cast<double>(best.size() - 1)) : 0;
    rows.push_back({&plan.treatments[t], static_cast<std::uint32_t>(best.size()), mean, sd});
  }
  return rows;
}

std::vector<std::string> SummaryLines(
    const SweepPlan& plan, const std::map<std::uint32_t, pb::RunCheckpoint>& checkpoints) {
  std::vector<std::vector<const pb::RunCheckpoint*>> runs(plan.treatments.size());
  std::vector<std::optional<double>> final_best(plan.runs.size());
  for (std::uint32_t index = 0; index < plan.runs.size(); ++index) {
    const auto it = checkpoints.find(index);
    if (it != checkpoints.end() && !it->second.generations().empty()) {
      runs[plan.runs[index].treatment].push_back(&it->second);
      final_best[index] = it->second.best_fitness();
    }
  }
  const std::vector<SummaryRow> rows = SummaryRows(plan, final_best);
  std::vector<std::string> lines;
  for (std::size_t t = 0; t < plan.treatments.size(); ++t) {
    const std::string& name = plan.treatments[t].name;
    if (runs[t].empty()) {
      lines.push_back(name + ": no run started");
      continue;
    }
    std::size_t rejected = 0;
    std::size_t still = 0;
    for (const pb::RunCheckpoint* run : runs[t]) {
      if (run->best_fitness() > 0.0) continue;
      ++(AllRejected(*run) ? rejected : still);
    }
    const SummaryRow& row = rows[t];
    std::string line = name + ": final best " + Fixed(row.mean, 2) + " m (sd " + Fixed(row.sd, 2) +
                       ") over " + Count(row.runs_finished, "run");
    const std::size_t zeros = rejected + still;
    if (zeros > 0) {
      line += zeros == row.runs_finished ? "; every run ended at 0: "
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
