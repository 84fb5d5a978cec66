// Best-so-far series kept a run; the view summarises them a treatment and a generation.
#include "master/sweep/sweep_history.h"

#include <algorithm>
#include <limits>

namespace ribo {
namespace {

namespace pb = ::ribo::v1;

std::uint32_t Clamped(std::uint64_t v) {
  return static_cast<std::uint32_t>(
      std::min<std::uint64_t>(v, std::numeric_limits<std::uint32_t>::max()));
}

}  // namespace

SweepHistory::SweepHistory(const SweepPlan& plan,
                           const std::map<std::uint32_t, pb::RunCheckpoint>& checkpoints)
    : plan_(plan), runs_(plan.runs.size()) {
  for (const auto& [run, checkpoint] : checkpoints) Record(run, checkpoint);
}

void SweepHistory::See(std::uint32_t run, const pb::RunCheckpoint& checkpoint) {
  Record(run, checkpoint);
}

// The run's series again from its checkpoint's records: a checkpoint holds them all, so a
// generation seen twice is counted once.
void SweepHistory::Record(std::uint32_t run, const pb::RunCheckpoint& checkpoint) {
  if (run >= runs_.size()) return;
  RunHistory& history = runs_[run];
  const std::size_t generations = std::min<std::size_t>(
      static_cast<std::size_t>(checkpoint.generations_size()), plan_.generations);
  history.best_so_far.resize(generations);
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t g = 0; g < generations; ++g) {
    best = std::max(best, checkpoint.generations(static_cast<int>(g)).best_fitness());
    history.best_so_far[g] = best;
  }
  history.finished = checkpoint.finished() || generations == plan_.generations;
}

std::vector<std::pair<std::string, double>> SweepHistory::BestByTreatment() const {
  std::map<std::string, double> best;
  for (std::size_t run = 0; run < runs_.size(); ++run) {
    if (runs_[run].best_so_far.empty()) continue;
    const std::string& name = plan_.treatments[plan_.runs[run].treatment].name;
    const double fitness = runs_[run].best_so_far.back();
    const auto [it, added] = best.emplace(name, fitness);
    if (!added) it->second = std::max(it->second, fitness);
  }
  return {best.begin(), best.end()};
}

pb::LiveView SweepHistory::View(const Live& now) const {
  pb::LiveView view;
  view.set_sweep(plan_.name.empty() ? plan_.sweep_id : plan_.name);
  view.set_epoch(Clamped(now.epoch));
  view.set_generations(plan_.generations);
  view.set_run_generations_done(Clamped(now.progress.generations_done));
  view.set_run_generations(Clamped(now.progress.generations_total));
  view.set_runs_done(now.progress.runs_done);
  view.set_runs(now.progress.runs_total);
  view.set_workers(Clamped(now.workers));
  view.set_jobs_in_flight(Clamped(now.jobs_in_flight));
  view.set_evaluations(Clamped(now.progress.evaluations));
  view.set_done(now.progress.runs_done == now.progress.runs_total);
  for (std::uint32_t t = 0; t < plan_.treatments.size(); ++t) {
    pb::LiveTreatment* out = view.add_treatments();
    out->set_name(plan_.treatments[t].name);
    std::vector<const RunHistory*> runs;
    for (std::size_t run = 0; run < runs_.size(); ++run) {
      if (plan_.runs[run].treatment == t) runs.push_back(&runs_[run]);
    }
    out->set_runs(Clamped(runs.size()));
    std::size_t longest = 0;
    for (const RunHistory* run : runs) {
      if (!run->best_so_far.empty()) {
        out->set_runs_started(out->runs_started() + 1);
        const double best = run->best_so_far.back();
        if (!out->has_best_fitness() || best > out->best_fitness()) out->set_best_fitness(best);
      }
      if (run->finished) out->set_runs_done(out->runs_done() + 1);
      longest = std::max(longest, run->best_so_far.size());
    }
    for (std::size_t g = 0; g < longest; ++g) {
      pb::LivePoint* point = out->add_curve();
      point->set_generation(Clamped(g));
      double sum = 0.0;
      double low = std::numeric_limits<double>::infinity();
      double high = -low;
      std::uint32_t n = 0;
      for (const RunHistory* run : runs) {
        if (g >= run->best_so_far.size()) continue;
        const double v = run->best_so_far[g];
        sum += v;
        low = std::min(low, v);
        high = std::max(high, v);
        ++n;
      }
      point->set_runs(n);
      point->set_mean(sum / n);
      point->set_min(low);
      point->set_max(high);
    }
  }
  return view;
}

}  // namespace ribo
