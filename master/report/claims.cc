// Claims checked against a report.
#include "master/report/claims.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>

#include "common/proto/convert.h"
#include "common/util/number_text.h"
#include "master/report/report_data.h"
#include "master/report/statistics.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;

// ---------------------------------------------------------------------------------------------
// Checking
// ---------------------------------------------------------------------------------------------

// The sweep's treatment for each claim treatment, or why there is none.
struct Match {
  const pb::TreatmentResult* result = nullptr;
  std::string missing;  // "60x10 (...)" when result is null.
};

// Which part of the model a sweep treatment has otherwise than a claim treatment, or nothing.
// The claim's settings are read under the model the sweep was begun under: a claims file names
// treatments, and a field it leaves unset means what it meant to that sweep.
std::optional<std::string> Differs(const TreatmentPlan& t, const ClaimsPlan::Model& wanted,
                                   const pb::ClaimTreatment& declared) {
  if (!(t.layout == wanted.layout)) return "another ribbon";
  // The sweep and the claims file were validated, so their simulations convert.
  Result<PhysicsConfig> converted = PhysicsFromProto(t.simulation);
  PhysicsConfig physics = converted ? *converted : PhysicsConfig{};
  pb::SimulationSpec claimed = declared.simulation();
  ApplyDefaultsOfModel(t.model, &claimed);
  Result<PhysicsConfig> resolved = PhysicsFromProto(claimed);
  const PhysicsConfig& want = resolved ? *resolved : wanted.physics;
  physics.engine = want.engine;  // The same model either way.
  if (!(t.folding == wanted.folding) || !(physics == want)) return "another simulation";
  // The population is budget, as the runs and generations are: claims hold for any.
  NeatConfig neat = t.neat;
  neat.population_size = wanted.neat.population_size;
  if (!(neat == wanted.neat)) return "other NEAT settings";
  return std::nullopt;
}

Match MatchTreatment(const pb::ClaimTreatment& wanted, const ClaimsPlan::Model& model,
                     const SweepPlan& plan, const pb::Report& report) {
  Match match;
  const TreatmentPlan* found = nullptr;
  for (const TreatmentPlan& t : plan.treatments) {
    if (t.name == wanted.id()) found = &t;
  }
  // In a report of several sweeps, a plain id names the one SWEEP/ID there is.
  if (!found && wanted.id().find('/') == std::string::npos) {
    std::vector<const TreatmentPlan*> qualified;
    for (const TreatmentPlan& t : plan.treatments) {
      const std::size_t slash = t.name.find('/');
      if (slash != std::string::npos && t.name.substr(slash + 1) == wanted.id())
        qualified.push_back(&t);
    }
    if (qualified.size() > 1) {
      match.missing = wanted.id() + " (several sweeps have a treatment " + wanted.id() +
                      "; name one as SWEEP/" + wanted.id() + ")";
      return match;
    }
    if (qualified.size() == 1) found = qualified.front();
  }
  if (found) {
    if (const auto differs = Differs(*found, model, wanted)) {
      match.missing = wanted.id() + " (the sweep's " + wanted.id() + " has " + *differs + ")";
      return match;
    }
  } else {
    int candidates = 0;
    for (const TreatmentPlan& t : plan.treatments) {
      if (!Differs(t, model, wanted)) {
        found = &t;
        ++candidates;
      }
    }
    if (candidates > 1) {
      match.missing = wanted.id() + " (several treatments have its ribbon and settings; name one " +
                      wanted.id() + ")";
      return match;
    }
  }
  if (!found) {
    match.missing = wanted.id();
    return match;
  }
  for (const pb::TreatmentResult& t : report.treatments()) {
    if (t.name() == found->name) match.result = &t;
  }
  if (!match.result || match.result->runs().empty()) {
    match.result = nullptr;
    match.missing = wanted.id() + " (no run of " + found->name + " has finished a generation)";
  }
  return match;
}

// The last generation every run of the treatment reached.
int LastCommonGeneration(const pb::TreatmentResult& t) {
  int generations = std::numeric_limits<int>::max();
  for (const pb::RunResult& run : t.runs())
    generations = std::min(generations, run.best_so_far_size());
  return generations - 1;
}

std::vector<double> BestAt(const pb::TreatmentResult& t, int g) {
  std::vector<double> best;
  for (const pb::RunResult& run : t.runs()) {
    if (run.best_so_far_size() > g) best.push_back(run.best_so_far(g));
  }
  return best;
}

// The rescore `name`'s number of each run's best robot the claim asks for.
std::vector<double> RescoredSample(const pb::TreatmentResult& t, const pb::Rescored& rescored) {
  std::vector<double> sample;
  for (const pb::RunResult& run : t.runs()) {
    for (const pb::RescoredRun& r : run.rescored()) {
      if (r.name() != rescored.name()) continue;
      switch (rescored.measure()) {
        case pb::AS_EVOLVED:
          sample.push_back(r.as_evolved());
          break;
        case pb::MOTORS_HELD_TRAVEL:
          sample.push_back(r.motors_held_travel());
          break;
        default:
          sample.push_back(r.mean_over_seeds());
          break;
      }
    }
  }
  return sample;
}

// What a claim compares of a treatment at generation g: the best fitness so far, or for a
// claim on re-scored robots their rescore's number (of the last generation read).
std::vector<double> SampleOf(const pb::Claim& claim, const pb::TreatmentResult& t, int g) {
  return claim.has_rescored() ? RescoredSample(t, claim.rescored()) : BestAt(t, g);
}

// Why two samples cannot be tested, or nothing.
std::optional<std::string> Untestable(const pb::TreatmentComparison& x, std::size_t a,
                                      std::size_t b) {
  const auto runs = [](const std::string& id, std::size_t n) {
    return id + " has " + Count(n, "run");
  };
  if (a >= 2 && b >= 2) return std::nullopt;
  return (a < 2 ? runs(x.first(), a) : runs(x.second(), b)) + "; a test needs 2 of each";
}

// A comparison's statistics at one budget, raw: the verdict waits for the family's adjustment.
// Two samples without spread have no t statistic; they differ for certain (p 0) or not at all
// (p 1), and lie within the margin for certain or not.
void Measure(const pb::Claim& claim, const pb::TreatmentComparison& x, const std::vector<double>& a,
             const std::vector<double>& b, std::optional<double> margin,
             pb::ClaimComparisonResult* r) {
  r->set_first(x.first());
  r->set_second(x.second());
  r->set_expect(x.expect());
  const double difference = Summarize(a).mean - Summarize(b).mean;
  r->set_difference_of_means(difference);
  if (margin) r->set_margin(*margin);
  if (const auto why = Untestable(x, a.size(), b.size())) {
    r->set_untestable(*why);
    return;
  }
  const auto student = StudentTTest(a, b);
  const auto welch = WelchTTest(a, b);
  if (student) r->set_student_p(student->p);
  if (welch) r->set_welch_p(welch->p);
  if (const auto ci = WelchInterval(a, b)) {
    r->set_ci_low(ci->low);
    r->set_ci_high(ci->high);
  } else {
    r->set_ci_low(difference);  // No spread: the difference is known exactly.
    r->set_ci_high(difference);
  }
  const auto ranks = MannWhitneyU(a, b);
  r->set_mann_whitney_u(ranks->u);
  r->set_mann_whitney_p(ranks->p);
  r->set_a12(*VarghaDelaneyA12(a, b));
  const double certain = difference != 0.0 ? 0.0 : 1.0;  // Both samples without spread.
  switch (claim.test()) {
    case pb::MANN_WHITNEY:
      r->set_p(ranks->p);
      break;
    case pb::WELCH:
      r->set_p(welch ? welch->p : certain);
      break;
    default:
      r->set_p(student ? student->p : certain);
      break;
  }
  if (margin) {
    const auto equivalence = WelchEquivalence(a, b, *margin);
    r->set_equivalence_p(equivalence ? equivalence->p
                                     : (std::abs(difference) < *margin ? 0.0 : 1.0));
  }
}

// -1, 0 or +1: whether `first` is significantly below `second`, not, or above, by the adjusted
// p; the direction of a rank test is A12's, of a t-test the difference of means'.
int Significance(const pb::ClaimComparisonResult& r, pb::ClaimTest test, double level) {
  if (!(r.adjusted_p() < level)) return 0;
  const double direction = test == pb::MANN_WHITNEY ? r.a12() - 0.5 : r.difference_of_means();
  return direction > 0 ? 1 : (direction < 0 ? -1 : 0);
}

// What a comparison's adjusted outcome means for its expectation. Equivalence is read before
// difference: a difference inside the margin, even a significant one, is one the claim calls
// none.
pb::ClaimVerdict ComparisonVerdict(const pb::ClaimComparisonResult& r, pb::ClaimTest test,
                                   double level) {
  if (r.has_untestable()) return pb::NOT_TESTABLE;
  const int sign = Significance(r, test, level);
  switch (r.expect()) {
    case pb::GREATER:
      return sign > 0 ? pb::HOLDS : (sign < 0 ? pb::CONTRADICTED : pb::NOT_SIGNIFICANT);
    case pb::NOT_LESS:
      return sign < 0 ? pb::CONTRADICTED : pb::HOLDS;
    case pb::NO_DIFFERENCE:
      if (r.adjusted_equivalence_p() < level) return pb::HOLDS;
      return sign != 0 ? pb::CONTRADICTED : pb::INCONCLUSIVE;
    case pb::MEAN_GREATER:
      if (sign < 0) return pb::CONTRADICTED;
      return r.difference_of_means() > 0 ? pb::HOLDS : pb::NOT_SIGNIFICANT;
    case pb::EXPECTATION_UNSPECIFIED:
      break;
  }
  return pb::NOT_SIGNIFICANT;
}

// The verdicts of a check whose p values the family has adjusted.
void Decide(const pb::Claim& claim, pb::ClaimCheck* check) {
  if (claim.kind_case() != pb::Claim::kComparisons) {
    if (!check->has_p()) {
      check->set_verdict(pb::NOT_TESTABLE);
    } else if (check->adjusted_p() < claim.level()) {
      check->set_verdict(pb::HOLDS);
    } else {
      check->set_verdict(check->adjusted_opposite_p() < claim.level() ? pb::CONTRADICTED
                                                                      : pb::NOT_SIGNIFICANT);
    }
    return;
  }
  int contradicted = 0;
  int holding = 0;
  int significant = 0;
  int untestable = 0;
  int inconclusive = 0;
  for (pb::ClaimComparisonResult& r : *check->mutable_comparisons()) {
    r.set_verdict(ComparisonVerdict(r, claim.test(), claim.level()));
    contradicted += r.verdict() == pb::CONTRADICTED;
    holding += r.verdict() == pb::HOLDS;
    untestable += r.verdict() == pb::NOT_TESTABLE;
    inconclusive += r.verdict() == pb::INCONCLUSIVE;
    significant += r.expect() != pb::NO_DIFFERENCE && !r.has_untestable() &&
                   Significance(r, claim.test(), claim.level()) > 0;
  }
  const int n = check->comparisons_size();
  const int required =
      claim.comparisons().min_holding() ? static_cast<int>(claim.comparisons().min_holding()) : n;
  if (contradicted > 0) {
    check->set_verdict(pb::CONTRADICTED);
  } else if (holding >= required &&
             significant >= static_cast<int>(claim.comparisons().min_significant())) {
    check->set_verdict(pb::HOLDS);
  } else if (untestable > 0) {
    check->set_verdict(pb::NOT_TESTABLE);
  } else if (inconclusive > 0 && holding + inconclusive == n) {
    check->set_verdict(pb::INCONCLUSIVE);
  } else {
    check->set_verdict(pb::NOT_SIGNIFICANT);
  }
  check->set_count(
      static_cast<std::uint32_t>(claim.comparisons().min_significant() ? significant : holding));
  check->set_total(static_cast<std::uint32_t>(n));
}

using Matches = std::map<std::string, const pb::TreatmentResult*>;

// The paper's mean of a claim treatment, as the claim gives it.
std::optional<double> PaperMean(const pb::Claim& claim, const std::string& id) {
  for (const pb::PaperFigures& f : claim.paper()) {
    if (f.treatment() == id && f.has_mean()) return f.mean();
  }
  return std::nullopt;
}

// The equivalence margin of a comparison, in the compared unit; the claims file was checked,
// so a share's reference has a paper mean.
std::optional<double> MarginOf(const pb::Claim& claim, const pb::TreatmentComparison& x) {
  if (x.expect() != pb::NO_DIFFERENCE || !claim.has_margin()) return std::nullopt;
  const pb::EquivalenceMargin& m = claim.margin();
  if (m.has_absolute()) return m.absolute();
  const std::string& reference = m.has_reference() ? m.reference() : x.second();
  return m.share_of_paper() * std::abs(PaperMean(claim, reference).value_or(0.0));
}

pb::ClaimCheck CheckComparisons(const pb::Claim& claim, const Matches& matches, int g) {
  pb::ClaimCheck check;
  check.set_generation(static_cast<std::uint32_t>(g));
  for (const pb::TreatmentComparison& x : claim.comparisons().comparison()) {
    Measure(claim, x, SampleOf(claim, *matches.at(x.first()), g),
            SampleOf(claim, *matches.at(x.second()), g), MarginOf(claim, x),
            check.add_comparisons());
  }
  return check;
}

// The length of the run's best robot so far at generation g.
std::optional<std::uint32_t> BestLengthAt(const pb::RunResult& run, int g) {
  if (run.best_segments_so_far_size() <= g) return std::nullopt;
  return run.best_segments_so_far(g);
}

pb::ClaimCheck CheckLengthShare(const pb::Claim& claim, const Matches& matches, int g) {
  const pb::LengthShare& share = claim.length_share();
  pb::ClaimCheck check;
  check.set_generation(static_cast<std::uint32_t>(g));
  std::uint32_t count = 0;
  std::uint32_t total = 0;
  for (const std::string& id : share.treatments()) {
    for (const pb::RunResult& run : matches.at(id)->runs()) {
      const auto length = BestLengthAt(run, g);
      if (!length) continue;
      ++total;
      count += *length == share.segments();
    }
  }
  check.set_count(count);
  check.set_total(total);
  check.set_share(total ? static_cast<double>(count) / total : 0.0);
  const double above = BinomialUpperTail(count, total, share.min_share());
  const double below = 1.0 - BinomialUpperTail(count + 1, total, share.min_share());
  if (total > 0) {
    check.set_p(above);
    check.set_opposite_p(below);
  }
  return check;
}

pb::ClaimCheck CheckFoldCollisionShare(const pb::Claim& claim, const Matches& matches, int g) {
  const pb::FoldCollisionShare& share = claim.fold_collision_share();
  pb::ClaimCheck check;
  check.set_generation(static_cast<std::uint32_t>(g));
  const int generations = std::min(static_cast<int>(share.generations()), g + 1);
  std::vector<double> shares;
  for (const std::string& id : share.treatments()) {
    for (const pb::RunResult& run : matches.at(id)->runs()) {
      if (run.fold_collision_share_size() < generations) continue;
      double sum = 0.0;
      for (int i = 0; i < generations; ++i) sum += run.fold_collision_share(i);
      shares.push_back(sum / generations);
    }
  }
  const SampleSummary s = Summarize(shares);
  check.set_total(static_cast<std::uint32_t>(shares.size()));
  check.set_count(static_cast<std::uint32_t>(
      std::ranges::count_if(shares, [&](double x) { return x > share.min_share(); })));
  check.set_share(s.mean);
  const auto test = OneSampleTTest(shares, share.min_share());
  if (test) {
    check.set_p(UpperTPValue(test->t, test->df));
    check.set_opposite_p(UpperTPValue(-test->t, test->df));
  } else if (shares.size() >= 2) {
    // Every run the same share: certainly above, below, or neither.
    check.set_p(s.mean > share.min_share() ? 0.0 : 1.0);
    check.set_opposite_p(s.mean < share.min_share() ? 0.0 : 1.0);
  }
  return check;
}

pb::ClaimCheck CheckAt(const pb::Claim& claim, const Matches& matches, int g) {
  switch (claim.kind_case()) {
    case pb::Claim::kComparisons:
      return CheckComparisons(claim, matches, g);
    case pb::Claim::kLengthShare:
      return CheckLengthShare(claim, matches, g);
    case pb::Claim::kFoldCollisionShare:
      return CheckFoldCollisionShare(claim, matches, g);
    case pb::Claim::KIND_NOT_SET:
      break;
  }
  return {};
}

// The claim treatment ids a claim uses, in order of first use.
std::vector<std::string> UsedTreatments(const pb::Claim& claim) {
  std::vector<std::string> ids;
  const auto add = [&ids](const std::string& id) {
    if (std::ranges::find(ids, id) == ids.end()) ids.push_back(id);
  };
  for (const pb::TreatmentComparison& x : claim.comparisons().comparison()) {
    add(x.first());
    add(x.second());
  }
  for (const std::string& id : claim.length_share().treatments()) add(id);
  for (const std::string& id : claim.fold_collision_share().treatments()) add(id);
  return ids;
}

std::string PaperLine(const pb::Claim& claim) {
  std::string line;
  for (const pb::PaperFigures& f : claim.paper()) {
    if (!line.empty()) line += "; ";
    line += f.treatment() + ":";
    if (f.has_mean()) line += " " + Fixed(f.mean(), 2);
    if (f.has_sd()) line += " (sd " + Fixed(f.sd(), 2) + ")";
    if (f.has_runs()) line += ", " + Count(f.runs(), "run");
    if (f.has_motors()) line += ", " + Count(f.motors(), "motor");
  }
  if (claim.has_paper_note()) line += (line.empty() ? "" : "; ") + claim.paper_note();
  return line;
}

// Every test of a claims file at one budget is one family: each comparison's test, each
// equivalence's two one-sided tests (their larger p), and both directions of each share claim.
// Holm's adjustment, unless the file is uncorrected, is written beside each raw p.
void AdjustFamily(const std::vector<pb::ClaimCheck*>& family, pb::Correction correction) {
  std::vector<double> raw;
  std::vector<std::function<void(double)>> store;
  for (pb::ClaimCheck* check : family) {
    if (check->has_p()) {
      raw.push_back(check->p());
      store.emplace_back([check](double p) { check->set_adjusted_p(p); });
      raw.push_back(check->opposite_p());
      store.emplace_back([check](double p) { check->set_adjusted_opposite_p(p); });
    }
    for (pb::ClaimComparisonResult& r : *check->mutable_comparisons()) {
      if (r.has_p()) {
        raw.push_back(r.p());
        store.emplace_back([&r](double p) { r.set_adjusted_p(p); });
      }
      if (r.has_equivalence_p()) {
        raw.push_back(r.equivalence_p());
        store.emplace_back([&r](double p) { r.set_adjusted_equivalence_p(p); });
      }
    }
  }
  const std::vector<double> adjusted = correction == pb::NONE ? raw : HolmAdjusted(raw);
  for (std::size_t i = 0; i < raw.size(); ++i) store[i](adjusted[i]);
  for (pb::ClaimCheck* check : family)
    check->set_family_size(static_cast<std::uint32_t>(raw.size()));
}

std::string MarginText(const pb::Claim& claim) {
  if (!claim.has_margin()) return "";
  const pb::EquivalenceMargin& m = claim.margin();
  if (m.has_absolute()) return "+-" + Fixed(m.absolute(), 2);
  const std::string share = Fixed(100.0 * m.share_of_paper(), 0) + "% of the paper's mean of ";
  if (!m.has_reference()) return "+-" + share + "each comparison's second";
  return "+-" + share + m.reference() + " (" +
         Fixed(m.share_of_paper() * std::abs(PaperMean(claim, m.reference()).value_or(0.0)), 2) +
         ")";
}

// The figure that shows a claim: Fig. 7 for comparisons that all set a treatment with the
// collision rule against its twin without, Fig. 5 for other comparisons, the lengths chosen
// for a length share; none for the fold check's share of rejections.
std::string ClaimFigure(const pb::Claim& claim, const Matches& matches, const pb::Report& report) {
  switch (claim.kind_case()) {
    case pb::Claim::kComparisons: {
      const auto contrasted = [&](const pb::TreatmentComparison& x) {
        const std::string& a = matches.at(x.first())->name();
        const std::string& b = matches.at(x.second())->name();
        return std::any_of(report.collision_contrasts().begin(), report.collision_contrasts().end(),
                           [&](const auto& c) {
                             return (c.collisions_on() == a && c.collisions_off() == b) ||
                                    (c.collisions_on() == b && c.collisions_off() == a);
                           });
      };
      const auto& comparisons = claim.comparisons().comparison();
      return std::all_of(comparisons.begin(), comparisons.end(), contrasted) ? "fig7-collisions"
                                                                             : "fig5-final-best";
    }
    case pb::Claim::kLengthShare:
      return "lengths-chosen";
    default:
      return "";
  }
}

// The paper's mean, sd and runs as a sample summary.
void PaperSummary(const pb::PaperFigures& paper, pb::SampleSummary* out) {
  out->set_mean(paper.mean());
  if (paper.has_sd()) out->set_sd(paper.sd());
  if (paper.has_runs()) out->set_n(paper.runs());
}

// The paper's figures of a claim treatment, from the first claim that gives its mean.
const pb::PaperFigures* PaperFiguresOf(const pb::Claims& claims, const std::string& id) {
  for (const pb::Claim& claim : claims.claim()) {
    for (const pb::PaperFigures& f : claim.paper()) {
      if (f.treatment() == id && f.has_mean()) return &f;
    }
  }
  return nullptr;
}

// Every claim treatment the paper gives figures for, whether or not a claim of it is checked.
void AddPaperFigures(const ClaimsPlan& plan, const std::map<std::string, Match>& matched,
                     pb::ClaimsReport* out) {
  for (const pb::ClaimTreatment& treatment : plan.claims.treatment()) {
    const pb::PaperFigures* paper = PaperFiguresOf(plan.claims, treatment.id());
    if (!paper) continue;
    pb::ClaimTreatmentResult* t = out->add_paper_figures();
    t->set_id(treatment.id());
    PaperSummary(*paper, t->mutable_paper());
    const Match& m = matched.at(treatment.id());
    if (!m.result) continue;
    const int last = LastCommonGeneration(*m.result);
    t->set_treatment(m.result->name());
    t->set_generation(static_cast<std::uint32_t>(last));
    SummaryToProto(Summarize(BestAt(*m.result, last)), t->mutable_final_best());
  }
}

}  // namespace

pb::ClaimsReport CheckClaims(const ClaimsPlan& plan, const SweepPlan& sweep,
                             const pb::Report& report) {
  pb::ClaimsReport out;
  out.set_name(plan.claims.name());
  out.set_file(plan.source);
  out.set_correction(plan.claims.correction());
  if (plan.claims.has_paper_budget()) out.set_paper_budget(plan.claims.paper_budget());
  if (plan.claims.has_complete_sweep()) out.set_complete_sweep(plan.claims.complete_sweep());
  std::map<std::string, Match> matched;
  for (int i = 0; i < plan.claims.treatment_size(); ++i) {
    const pb::ClaimTreatment& t = plan.claims.treatment(i);
    matched[t.id()] = MatchTreatment(t, plan.models[i], sweep, report);
  }
  AddPaperFigures(plan, matched, &out);
  for (const pb::Claim& claim : plan.claims.claim()) {
    pb::ClaimResult* r = out.add_claims();
    r->set_id(claim.id());
    r->set_statement(claim.statement());
    r->set_source(claim.source());
    r->set_paper(PaperLine(claim));
    r->set_test(claim.test());
    r->set_level(claim.level());
    if (claim.has_margin()) r->set_margin(MarginText(claim));
    Matches matches;
    int last = std::numeric_limits<int>::max();
    const std::vector<std::string> used = UsedTreatments(claim);
    for (const std::string& id : used) {
      const Match& m = matched.at(id);
      if (!m.result) {
        r->add_missing(m.missing);
        continue;
      }
      if (claim.has_rescored() && RescoredSample(*m.result, claim.rescored()).empty()) {
        r->add_missing(id + " (no rescore " + claim.rescored().name() +
                       ": ribo-master rescore --name " + claim.rescored().name() + ")");
        continue;
      }
      matches[id] = m.result;
      last = std::min(last, LastCommonGeneration(*m.result));
    }
    if (r->missing_size() > 0 || last < 0) {
      r->mutable_final()->set_verdict(pb::NOT_IN_SWEEP);
      continue;
    }
    for (const std::string& id : used) {
      pb::ClaimTreatmentResult* t = r->add_treatments();
      t->set_id(id);
      t->set_treatment(matches[id]->name());
      t->set_generation(static_cast<std::uint32_t>(last));
      SummaryToProto(Summarize(SampleOf(claim, *matches[id], last)), t->mutable_final_best());
      for (const pb::PaperFigures& paper : claim.paper()) {
        if (paper.treatment() == id && paper.has_mean()) PaperSummary(paper, t->mutable_paper());
      }
    }
    r->set_figure(ClaimFigure(claim, matches, report));
    // Re-scored robots are the runs' best as read, so such a claim has one check, at the end.
    for (int g = claim.has_rescored() ? last : 0; g <= last; ++g) {
      *r->add_budget() = CheckAt(claim, matches, g);
    }
    *r->mutable_final() = *r->budget().rbegin();
  }
  // The families: the final checks, and each generation's budget checks.
  std::vector<pb::ClaimCheck*> finals;
  std::map<std::uint32_t, std::vector<pb::ClaimCheck*>> budgets;
  for (pb::ClaimResult& r : *out.mutable_claims()) {
    if (r.final().verdict() == pb::NOT_IN_SWEEP) continue;
    finals.push_back(r.mutable_final());
    for (pb::ClaimCheck& check : *r.mutable_budget()) budgets[check.generation()].push_back(&check);
  }
  AdjustFamily(finals, plan.claims.correction());
  for (const auto& [generation, family] : budgets) AdjustFamily(family, plan.claims.correction());
  for (int c = 0; c < out.claims_size(); ++c) {
    pb::ClaimResult& r = *out.mutable_claims(c);
    if (r.final().verdict() == pb::NOT_IN_SWEEP) continue;
    const pb::Claim& claim = plan.claims.claim(c);
    Decide(claim, r.mutable_final());
    for (pb::ClaimCheck& check : *r.mutable_budget()) Decide(claim, &check);
  }
  return out;
}

std::string VerdictName(pb::ClaimVerdict verdict) {
  switch (verdict) {
    case pb::HOLDS:
      return "holds";
    case pb::CONTRADICTED:
      return "contradicted";
    case pb::NOT_SIGNIFICANT:
      return "not significant";
    case pb::NOT_IN_SWEEP:
      return "not in this sweep";
    case pb::INCONCLUSIVE:
      return "inconclusive";
    case pb::NOT_TESTABLE:
      return "not testable";
    case pb::CLAIM_VERDICT_UNSPECIFIED:
      break;
  }
  return "unknown";
}

std::string ComparisonVerdictName(const pb::ClaimComparisonResult& c) {
  if (c.expect() == pb::NO_DIFFERENCE) {
    if (c.verdict() == pb::HOLDS) return "equivalent";
    if (c.verdict() == pb::CONTRADICTED) return "different";
  }
  return VerdictName(c.verdict());
}

std::string DescribeComparison(const pb::ClaimComparisonResult& c) {
  switch (c.expect()) {
    case pb::GREATER:
      return c.first() + " > " + c.second();
    case pb::NOT_LESS:
      return c.first() + " >= " + c.second();
    case pb::NO_DIFFERENCE:
      return c.first() + " = " + c.second();
    case pb::MEAN_GREATER:
      return c.first() + " mean > " + c.second();
    case pb::EXPECTATION_UNSPECIFIED:
      break;
  }
  return c.first() + " ? " + c.second();
}

}  // namespace ribo
