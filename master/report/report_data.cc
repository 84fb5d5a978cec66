// From checkpoints to the report's numbers.
#include "master/report/report_data.h"

#include <google/protobuf/util/message_differencer.h>

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/cppn/network.h"
#include "common/proto/convert.h"
#include "common/ribbon/decode.h"
#include "common/ribbon/fold_collision.h"
#include "common/ribbon/geometry.h"
#include "common/ribbon/self_avoiding.h"
#include "master/report/statistics.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;

std::string DescribeRibbon(const RibbonLayout& layout) {
  const std::string length = layout.variable ? std::to_string(layout.variable->min_segments) + "-" +
                                                   std::to_string(layout.variable->max_segments)
                                             : std::to_string(layout.segments);
  return length + " segments, a motor every " + std::to_string(layout.motor_spacing) +
         (layout.collisions == CollisionMode::kOn ? "" : ", collisions off");
}

// Where self-avoiding folding did not take the best genome's most desired fold: the genome
// designed again (the pattern alone does not say what the CPPN wanted). Empty for any other
// folding, or when the genome does not design the best pattern (not expected).
std::vector<Fallback> BestFallbacks(const TreatmentPlan& treatment,
                                    const pb::RunCheckpoint& checkpoint) {
  if (treatment.layout.folding != FoldingMode::kSelfAvoiding || !checkpoint.has_best_genome())
    return {};
  Result<Genome> genome = GenomeFromProto(checkpoint.best_genome());
  if (!genome) return {};
  Result<Network> network = Network::Compile(*genome);
  if (!network || !CheckRibbonNetwork(*network, treatment.layout, treatment.controller)) return {};
  std::vector<Fallback> fallbacks;
  const FoldPattern designed =
      DesignFolds(network.value(), treatment.layout, treatment.folding, &fallbacks);
  if (FormatFoldPattern(designed) != checkpoint.best_fold_pattern()) return {};
  return fallbacks;
}

// A robot as the treatment's printer folds `pattern`, with the fold check's verdict.
pb::FoldedRobot FoldedRobotOf(const TreatmentPlan& treatment, const FoldPattern& pattern,
                              const std::vector<Fallback>& fallbacks) {
  const FoldedRibbon ribbon =
      FoldRibbon(pattern, treatment.layout.motor_spacing, treatment.folding);
  const auto collision = treatment.layout.collisions == CollisionMode::kOn
                             ? FindFoldCollision(ribbon, treatment.folding.overlap_tolerance_m)
                             : std::nullopt;
  return FoldedRobotToProto(pattern, ribbon, collision, fallbacks);
}

// The run's best robot folded again from its pattern, for the gallery.
void AddBestRobot(const TreatmentPlan& treatment, const pb::RunCheckpoint& checkpoint,
                  pb::RunResult* out) {
  if (!checkpoint.has_best_fold_pattern()) return;
  const Result<FoldPattern> pattern =
      ParseFoldPattern(checkpoint.best_fold_pattern(), treatment.layout.motor_spacing);
  if (!pattern) return;  // Not expected: the master wrote it from a decoded genome.
  *out->mutable_best_robot() =
      FoldedRobotOf(treatment, *pattern, BestFallbacks(treatment, checkpoint));
}

void AddRun(const TreatmentPlan& treatment, const pb::RunCheckpoint& checkpoint,
            pb::RunResult* out) {
  out->set_run(checkpoint.run());
  out->set_finished(checkpoint.finished());
  out->set_final_best_fitness(checkpoint.best_fitness());
  out->set_best_segments(checkpoint.best_segments());
  out->set_best_motors(checkpoint.best_motors());
  // As the run keeps its best robot: the first generation's champion, then any strictly better.
  double best = -std::numeric_limits<double>::infinity();
  std::uint32_t best_segments = 0;
  for (const pb::GenerationRecord& g : checkpoint.generations()) {
    if (g.best_fitness() > best || out->best_so_far().empty()) {
      best = g.best_fitness();
      best_segments = g.best_segments();
    }
    out->add_evaluations(g.evaluations());
    out->add_best_so_far(best);
    out->add_best_segments_so_far(best_segments);
    out->add_fold_collision_share(g.fold_collision_share());
    if (g.best_fitness() > 0 && !out->has_first_viable_generation())
      out->set_first_viable_generation(g.generation());
    if (treatment.neat.search != SearchMode::kObjective) out->add_archive_size(g.archive_size());
    if (treatment.neat.search == SearchMode::kMapElites) {
      out->add_coverage(g.coverage());
      out->add_qd_score(g.qd_score());
    }
  }
  AddBestRobot(treatment, checkpoint, out);
}

// The design an elite's genome folds to, or nothing when it builds no robot (not expected: NEAT
// keeps genomes valid).
std::optional<pb::FoldedRobot> ElitesRobot(const TreatmentPlan& treatment,
                                           const pb::Genome& message) {
  Result<Genome> genome = GenomeFromProto(message);
  if (!genome) return std::nullopt;
  Result<Network> network = Network::Compile(*genome);
  if (!network || !CheckRibbonNetwork(*network, treatment.layout, treatment.controller))
    return std::nullopt;
  std::vector<Fallback> fallbacks;
  const FoldPattern pattern =
      DesignFolds(network.value(), treatment.layout, treatment.folding, &fallbacks);
  return FoldedRobotOf(treatment, pattern, fallbacks);
}

// A search mode's figures for a treatment, from its runs' last checkpoints: the final archive
// sizes, and for MAP-Elites the map of each cell's best elite over the runs.
void AddSearch(const TreatmentPlan& treatment, const std::vector<const pb::RunCheckpoint*>& runs,
               pb::TreatmentResult* t) {
  const NeatConfig& neat = treatment.neat;
  if (neat.search == SearchMode::kObjective && !neat.graded_rejection) return;
  pb::SearchResult* search = t->mutable_search();
  search->set_mode(neat.search == SearchMode::kNovelty     ? "novelty"
                   : neat.search == SearchMode::kMapElites ? "MAP-Elites"
                                                           : "objective");
  search->set_graded_rejection(neat.graded_rejection);
  if (neat.search == SearchMode::kObjective) return;
  std::vector<double> archive;
  std::vector<double> coverage;
  std::vector<double> qd;
  for (const pb::RunCheckpoint* run : runs) {
    const pb::GenerationRecord& last = run->generations(run->generations_size() - 1);
    archive.push_back(last.archive_size());
    coverage.push_back(last.coverage());
    qd.push_back(last.qd_score());
  }
  SummaryToProto(Summarize(archive), search->mutable_final_archive_size());
  if (neat.search != SearchMode::kMapElites) return;
  SummaryToProto(Summarize(coverage), search->mutable_final_coverage());
  SummaryToProto(Summarize(qd), search->mutable_final_qd_score());
  const MapElitesConfig& grid = neat.map_elites;
  search->set_height_bins(grid.height_bins);
  search->set_fold_bins(grid.fold_bins);
  search->set_max_height_ratio(grid.max_height_ratio);
  // The best elite of each cell over the runs; the first run's of equals.
  std::map<std::uint32_t, std::pair<const pb::Elite*, std::uint32_t>> best;
  for (const pb::RunCheckpoint* run : runs) {
    for (const pb::Elite& elite : run->neat().elites()) {
      if (elite.cell() >= grid.cells()) continue;
      auto [it, fresh] = best.try_emplace(elite.cell(), &elite, run->run());
      if (!fresh && elite.fitness() > it->second.first->fitness())
        it->second = {&elite, run->run()};
    }
  }
  for (const auto& [cell, holder] : best) {
    const auto& [elite, run] = holder;
    pb::GridCell* out = search->add_grid();
    out->set_height_bin(cell / grid.fold_bins);
    out->set_fold_bin(cell % grid.fold_bins);
    out->set_fitness(elite->fitness());
    out->set_run(run);
    if (elite->niche_size() == 2) {
      out->set_height_ratio(elite->niche(0));
      out->set_fold_share(elite->niche(1));
    }
    if (auto robot = ElitesRobot(treatment, elite->genome())) *out->mutable_robot() = *robot;
  }
}

// Mean, spread and range of the best fitness so far across runs, for as many generations as
// every run has reached.
void AddCurve(pb::TreatmentResult* t) {
  if (t->runs().empty()) return;
  int generations = std::numeric_limits<int>::max();
  for (const pb::RunResult& run : t->runs())
    generations = std::min(generations, run.best_so_far_size());
  pb::FitnessCurve* curve = t->mutable_curve();
  for (int g = 0; g < generations; ++g) {
    std::vector<double> best;
    double evaluations = 0;
    for (const pb::RunResult& run : t->runs()) {
      best.push_back(run.best_so_far(g));
      evaluations += static_cast<double>(run.evaluations(g));
    }
    const SampleSummary s = Summarize(best);
    curve->add_evaluations(evaluations / static_cast<double>(best.size()));
    curve->add_mean(s.mean);
    curve->add_sd(s.sd);
    curve->add_min(s.min);
    curve->add_max(s.max);
  }
}

std::vector<double> FinalBest(const pb::TreatmentResult& t) {
  std::vector<double> values;
  for (const pb::RunResult& run : t.runs()) values.push_back(run.final_best_fitness());
  return values;
}

void AddComparison(const pb::TreatmentResult& a, const pb::TreatmentResult& b, pb::Report* report) {
  const std::vector<double> x = FinalBest(a);
  const std::vector<double> y = FinalBest(b);
  if (x.empty() || y.empty()) return;
  pb::Comparison* c = report->add_comparisons();
  c->set_first(a.name());
  c->set_second(b.name());
  c->set_difference_of_means(Summarize(x).mean - Summarize(y).mean);
  if (const auto u = MannWhitneyU(x, y)) {
    c->set_mann_whitney_u(u->u);
    c->set_mann_whitney_p(u->p);
    c->set_mann_whitney_exact(u->exact);
  }
  if (const auto a12 = VarghaDelaneyA12(x, y)) c->set_a12(*a12);
  if (const auto interval = WelchInterval(x, y)) {
    c->set_ci_low(interval->low);
    c->set_ci_high(interval->high);
  }
  const auto student = StudentTTest(x, y);
  const auto welch = WelchTTest(x, y);
  c->set_testable(student.has_value() && welch.has_value());
  if (!c->testable()) return;
  c->set_student_t(student->t);
  c->set_student_df(student->df);
  c->set_student_p(student->p);
  c->set_welch_t(welch->t);
  c->set_welch_df(welch->df);
  c->set_welch_p(welch->p);
}

// Treatments that differ in the collision rule and nothing else: ribbon, folding, simulation,
// controller and NEAT the same.
bool SameRibbonButCollisions(const TreatmentPlan& a, const TreatmentPlan& b) {
  RibbonLayout x = a.layout;
  RibbonLayout y = b.layout;
  if (x.collisions == y.collisions) return false;
  x.collisions = y.collisions;
  return x == y && a.folding == b.folding && a.controller == b.controller && a.neat == b.neat &&
         google::protobuf::util::MessageDifferencer::Equals(a.simulation, b.simulation);
}

}  // namespace

void SummaryToProto(const SampleSummary& s, pb::SampleSummary* out) {
  out->set_n(static_cast<std::uint32_t>(s.n));
  out->set_mean(s.mean);
  out->set_sd(s.sd);
  out->set_min(s.min);
  out->set_max(s.max);
}

const pb::TreatmentResult* FindTreatment(const pb::Report& report, const std::string& name) {
  for (const pb::TreatmentResult& t : report.treatments()) {
    if (t.name() == name) return &t;
  }
  return nullptr;
}

std::optional<std::string> InProgress(const pb::Report& report) {
  std::uint64_t finished = 0;
  std::uint64_t planned = 0;
  std::uint64_t written = 0;
  for (const pb::TreatmentResult& t : report.treatments()) {
    planned += t.runs_planned();
    for (const pb::RunResult& run : t.runs()) {
      finished += run.finished() ? 1 : 0;
      written += std::min<std::uint64_t>(static_cast<std::uint64_t>(run.best_so_far_size()),
                                         report.generations());
    }
  }
  if (finished >= planned) return std::nullopt;
  return "in progress: " + std::to_string(written) + " of " +
         std::to_string(planned * report.generations()) + " run-generations written, " +
         std::to_string(finished) + " of " + std::to_string(planned) + " runs finished";
}

pb::Report BuildReport(const SweepPlan& plan,
                       const std::map<std::uint32_t, pb::RunCheckpoint>& checkpoints) {
  pb::Report report;
  report.set_sweep_name(plan.name);
  report.set_generations(plan.generations);
  for (const TreatmentPlan& treatment : plan.treatments) {
    pb::TreatmentResult* t = report.add_treatments();
    t->set_name(treatment.name);
    t->set_ribbon(DescribeRibbon(treatment.layout));
    t->set_motor_spacing(treatment.layout.motor_spacing);
    t->set_variable_length(treatment.layout.variable.has_value());
    t->set_segments(treatment.layout.variable ? 0 : treatment.layout.segments);
    t->set_motors(treatment.layout.variable
                      ? 0
                      : MotorCount(treatment.layout.segments, treatment.layout.motor_spacing));
    t->set_collisions(treatment.layout.collisions == CollisionMode::kOn);
    t->set_runs_planned(treatment.runs);
    t->set_population_size(treatment.neat.population_size);
  }
  std::vector<std::vector<const pb::RunCheckpoint*>> runs_of(plan.treatments.size());
  for (std::uint32_t index = 0; index < plan.runs.size(); ++index) {
    const auto it = checkpoints.find(index);
    if (it == checkpoints.end() || it->second.generations().empty()) continue;
    const RunId& id = plan.runs[index];
    AddRun(plan.treatments[id.treatment], it->second,
           report.mutable_treatments(static_cast<int>(id.treatment))->add_runs());
    runs_of[id.treatment].push_back(&it->second);
  }
  for (std::size_t i = 0; i < plan.treatments.size(); ++i) {
    AddSearch(plan.treatments[i], runs_of[i], report.mutable_treatments(static_cast<int>(i)));
  }
  for (pb::TreatmentResult& t : *report.mutable_treatments()) {
    SummaryToProto(Summarize(FinalBest(t)), t.mutable_final_best());
    t.set_runs_never_viable(static_cast<std::uint32_t>(std::count_if(
        t.runs().begin(), t.runs().end(),
        [](const pb::RunResult& run) { return !run.has_first_viable_generation(); })));
    AddCurve(&t);
    if (!t.variable_length()) continue;
    std::map<std::uint32_t, std::uint32_t> lengths;
    for (const pb::RunResult& run : t.runs()) ++lengths[run.best_segments()];
    for (const auto& [segments, runs] : lengths) {
      pb::LengthCount* count = t.add_lengths();
      count->set_segments(segments);
      count->set_runs(runs);
    }
  }
  for (int a = 0; a < report.treatments_size(); ++a) {
    for (int b = a + 1; b < report.treatments_size(); ++b) {
      AddComparison(report.treatments(a), report.treatments(b), &report);
      if (SameRibbonButCollisions(plan.treatments[a], plan.treatments[b])) {
        pb::CollisionContrast* contrast = report.add_collision_contrasts();
        const bool a_on = plan.treatments[a].layout.collisions == CollisionMode::kOn;
        contrast->set_ribbon(
            DescribeRibbon(a_on ? plan.treatments[a].layout : plan.treatments[b].layout));
        contrast->set_collisions_on(a_on ? plan.treatments[a].name : plan.treatments[b].name);
        contrast->set_collisions_off(a_on ? plan.treatments[b].name : plan.treatments[a].name);
      }
    }
  }
  // The replay shows the best robot of the sweep that could be built: of the treatments with
  // the collision rule, whose parts cannot pass through each other, when there are any.
  const bool any_buildable =
      std::any_of(report.treatments().begin(), report.treatments().end(),
                  [](const pb::TreatmentResult& t) { return t.collisions() && !t.runs().empty(); });
  double best = -std::numeric_limits<double>::infinity();
  for (const pb::TreatmentResult& t : report.treatments()) {
    if (any_buildable && !t.collisions()) continue;
    for (const pb::RunResult& run : t.runs()) {
      if (run.final_best_fitness() > best && run.has_best_robot()) {
        best = run.final_best_fitness();
        report.set_replay_treatment(t.name());
        report.set_replay_run(run.run());
      }
    }
  }
  return report;
}

}  // namespace ribo
