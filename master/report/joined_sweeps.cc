// Treatments renamed and runs renumbered; the rest of each plan is kept as it was.
#include "master/report/joined_sweeps.h"

#include <utility>

namespace ribo {

Result<JoinedSweeps> JoinSweeps(std::vector<SweepToJoin> sweeps) {
  if (sweeps.empty()) return Error{"no sweep to report"};
  JoinedSweeps joined;
  if (sweeps.size() == 1) {
    joined.plan = std::move(sweeps.front().plan);
    joined.checkpoints = std::move(sweeps.front().checkpoints);
    joined.prefixes.emplace_back();
    return joined;
  }
  std::map<std::string, std::string> dir_of_name;
  std::string names;
  for (const SweepToJoin& sweep : sweeps) {
    if (sweep.plan.name.empty()) {
      return Error{sweep.dir +
                   ": the sweep has no name; a report of several sweeps names each "
                   "treatment SWEEP/TREATMENT (give the sweep file a name)"};
    }
    const auto [it, added] = dir_of_name.emplace(sweep.plan.name, sweep.dir);
    if (!added) {
      return Error{it->second + " and " + sweep.dir + " are both sweeps named \"" +
                   sweep.plan.name + "\"; a report of several sweeps names each treatment " +
                   "SWEEP/TREATMENT, so their names must differ"};
    }
    if (sweep.plan.generations != sweeps.front().plan.generations) {
      return Error{sweeps.front().dir + " has " + std::to_string(sweeps.front().plan.generations) +
                   " generations and " + sweep.dir + " " + std::to_string(sweep.plan.generations) +
                   "; a report compares runs at one budget (extend the shorter one: "
                   "`ribo-master resume DIR --generations N`)"};
    }
    names += (names.empty() ? "" : " + ") + sweep.plan.name;
  }
  joined.plan.name = names;
  joined.plan.generations = sweeps.front().plan.generations;
  joined.plan.base_seed = sweeps.front().plan.base_seed;
  for (SweepToJoin& sweep : sweeps) {
    const std::string prefix = sweep.plan.name + "/";
    const auto treatment_offset = static_cast<std::uint32_t>(joined.plan.treatments.size());
    const auto run_offset = static_cast<std::uint32_t>(joined.plan.runs.size());
    joined.plan.sweep_id += (joined.plan.sweep_id.empty() ? "" : "+") + sweep.plan.sweep_id;
    for (TreatmentPlan& t : sweep.plan.treatments) {
      t.name = prefix + t.name;
      joined.plan.treatments.push_back(std::move(t));
    }
    for (RunId run : sweep.plan.runs) {
      run.treatment += treatment_offset;
      joined.plan.runs.push_back(run);
    }
    for (auto& [run, checkpoint] : sweep.checkpoints) {
      if (run >= sweep.plan.runs.size()) continue;  // A file the plan does not name.
      joined.checkpoints.emplace(run + run_offset, std::move(checkpoint));
    }
    joined.prefixes.push_back(prefix);
  }
  return joined;
}

}  // namespace ribo
