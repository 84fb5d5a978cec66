// Claims checked against a report.
#include "master/report/claims.h"

#include <algorithm>
#include <limits>
#include <map>
#include <optional>

#include "common/proto/convert.h"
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
std::optional<std::string> Differs(const TreatmentPlan& t, const ClaimsPlan::Model& wanted) {
  if (!(t.layout == wanted.layout)) return "another ribbon";
  // The sweep was validated, so its simulation converts.
  Result<PhysicsConfig> converted = PhysicsFromProto(t.simulation);
  PhysicsConfig physics = converted ? *converted : PhysicsConfig{};
  physics.engine = wanted.physics.engine;  // The same model either way.
  if (!(t.folding == wanted.folding) || !(physics == wanted.physics)) return "another simulation";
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
  if (found) {
    if (const auto differs = Differs(*found, model)) {
      match.missing = wanted.id() + " (the sweep's " + wanted.id() + " has " + *differs + ")";
      return match;
    }
  } else {
    int candidates = 0;
    for (const TreatmentPlan& t : plan.treatments) {
      if (!Differs(t, model)) {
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

// -1, 0 or +1: whether a is significantly below, not, or significantly above b; nothing when a
// sample has fewer than two runs. Two samples without spread and with different means differ
// for certain.
std::optional<int> Significance(const std::vector<double>& a, const std::vector<double>& b,
                                pb::ClaimTest test, double level, std::optional<double>* student_p,
                                std::optional<double>* welch_p) {
  if (a.size() < 2 || b.size() < 2) return std::nullopt;
  const auto student = StudentTTest(a, b);
  const auto welch = WelchTTest(a, b);
  if (student) *student_p = student->p;
  if (welch) *welch_p = welch->p;
  const double difference = Summarize(a).mean - Summarize(b).mean;
  const int direction = difference > 0 ? 1 : (difference < 0 ? -1 : 0);
  const auto& chosen = test == pb::WELCH ? welch : student;
  if (chosen) return chosen->p < level ? direction : 0;
  return direction;  // Both without spread.
}

// What a comparison's outcome means for its expectation; an untestable one says nothing.
pb::ClaimVerdict ComparisonVerdict(pb::Expectation expect, std::optional<int> significance,
                                   double difference) {
  if (!significance) return pb::NOT_SIGNIFICANT;
  const int sign = *significance;
  switch (expect) {
    case pb::GREATER:
      return sign > 0 ? pb::HOLDS : (sign < 0 ? pb::CONTRADICTED : pb::NOT_SIGNIFICANT);
    case pb::NOT_LESS:
      return sign < 0 ? pb::CONTRADICTED : pb::HOLDS;
    case pb::NO_DIFFERENCE:
      return sign != 0 ? pb::CONTRADICTED : pb::HOLDS;
    case pb::MEAN_GREATER:
      if (sign < 0) return pb::CONTRADICTED;
      return difference > 0 ? pb::HOLDS : pb::NOT_SIGNIFICANT;
    case pb::EXPECTATION_UNSPECIFIED:
      break;
  }
  return pb::NOT_SIGNIFICANT;
}

using Matches = std::map<std::string, const pb::TreatmentResult*>;

pb::ClaimCheck CheckComparisons(const pb::Claim& claim, const Matches& matches, int g) {
  pb::ClaimCheck check;
  check.set_generation(static_cast<std::uint32_t>(g));
  int contradicted = 0;
  int holding = 0;
  int significant = 0;
  for (const pb::TreatmentComparison& x : claim.comparisons().comparison()) {
    const std::vector<double> a = SampleOf(claim, *matches.at(x.first()), g);
    const std::vector<double> b = SampleOf(claim, *matches.at(x.second()), g);
    std::optional<double> student_p;
    std::optional<double> welch_p;
    const std::optional<int> sign =
        Significance(a, b, claim.test(), claim.level(), &student_p, &welch_p);
    pb::ClaimComparisonResult* r = check.add_comparisons();
    r->set_first(x.first());
    r->set_second(x.second());
    r->set_expect(x.expect());
    r->set_difference_of_means(Summarize(a).mean - Summarize(b).mean);
    if (student_p) r->set_student_p(*student_p);
    if (welch_p) r->set_welch_p(*welch_p);
    r->set_verdict(ComparisonVerdict(x.expect(), sign, r->difference_of_means()));
    contradicted += r->verdict() == pb::CONTRADICTED;
    holding += r->verdict() == pb::HOLDS;
    significant += sign.value_or(0) > 0 && x.expect() != pb::NO_DIFFERENCE;
  }
  const int n = claim.comparisons().comparison_size();
  const int required =
      claim.comparisons().min_holding() ? static_cast<int>(claim.comparisons().min_holding()) : n;
  if (contradicted > 0) {
    check.set_verdict(pb::CONTRADICTED);
  } else if (holding >= required &&
             significant >= static_cast<int>(claim.comparisons().min_significant())) {
    check.set_verdict(pb::HOLDS);
  } else {
    check.set_verdict(pb::NOT_SIGNIFICANT);
  }
  check.set_count(
      static_cast<std::uint32_t>(claim.comparisons().min_significant() ? significant : holding));
  check.set_total(static_cast<std::uint32_t>(n));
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
  check.set_p(above);
  check.set_verdict(above < claim.level()
                        ? pb::HOLDS
                        : (below < claim.level() ? pb::CONTRADICTED : pb::NOT_SIGNIFICANT));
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
    const double below = UpperTPValue(-test->t, test->df);
    check.set_verdict(check.p() < claim.level()
                          ? pb::HOLDS
                          : (below < claim.level() ? pb::CONTRADICTED : pb::NOT_SIGNIFICANT));
  } else if (shares.size() >= 2 && s.mean != share.min_share()) {
    // Every run the same share: certainly above or below.
    check.set_p(s.mean > share.min_share() ? 0.0 : 1.0);
    check.set_verdict(s.mean > share.min_share() ? pb::HOLDS : pb::CONTRADICTED);
  } else {
    check.set_verdict(pb::NOT_SIGNIFICANT);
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

std::string Number(double v, int digits) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

std::string PaperLine(const pb::Claim& claim) {
  std::string line;
  for (const pb::PaperFigures& f : claim.paper()) {
    if (!line.empty()) line += "; ";
    line += f.treatment() + ":";
    if (f.has_mean()) line += " " + Number(f.mean(), 2);
    if (f.has_sd()) line += " (sd " + Number(f.sd(), 2) + ")";
    if (f.has_runs()) line += ", " + std::to_string(f.runs()) + " runs";
    if (f.has_motors())
      line += ", " + std::to_string(f.motors()) + (f.motors() == 1 ? " motor" : " motors");
  }
  if (claim.has_paper_note()) line += (line.empty() ? "" : "; ") + claim.paper_note();
  return line;
}

}  // namespace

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

pb::ClaimsReport CheckClaims(const ClaimsPlan& plan, const SweepPlan& sweep,
                             const pb::Report& report) {
  pb::ClaimsReport out;
  out.set_name(plan.claims.name());
  out.set_file(plan.source);
  std::map<std::string, Match> matched;
  for (int i = 0; i < plan.claims.treatment_size(); ++i) {
    const pb::ClaimTreatment& t = plan.claims.treatment(i);
    matched[t.id()] = MatchTreatment(t, plan.models[i], sweep, report);
  }
  for (const pb::Claim& claim : plan.claims.claim()) {
    pb::ClaimResult* r = out.add_claims();
    r->set_id(claim.id());
    r->set_statement(claim.statement());
    r->set_source(claim.source());
    r->set_paper(PaperLine(claim));
    r->set_test(claim.test());
    r->set_level(claim.level());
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
      const SampleSummary s = Summarize(SampleOf(claim, *matches[id], last));
      t->mutable_final_best()->set_n(static_cast<std::uint32_t>(s.n));
      t->mutable_final_best()->set_mean(s.mean);
      t->mutable_final_best()->set_sd(s.sd);
      t->mutable_final_best()->set_min(s.min);
      t->mutable_final_best()->set_max(s.max);
      for (const pb::PaperFigures& paper : claim.paper()) {
        if (paper.treatment() != id || !paper.has_mean()) continue;
        t->mutable_paper()->set_mean(paper.mean());
        if (paper.has_sd()) t->mutable_paper()->set_sd(paper.sd());
        if (paper.has_runs()) t->mutable_paper()->set_n(paper.runs());
      }
    }
    r->set_figure(ClaimFigure(claim, matches, report));
    // Re-scored robots are the runs' best as read, so such a claim has one check, at the end.
    for (int g = claim.has_rescored() ? last : 0; g <= last; ++g) {
      *r->add_budget() = CheckAt(claim, matches, g);
    }
    *r->mutable_final() = *r->budget().rbegin();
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
    case pb::CLAIM_VERDICT_UNSPECIFIED:
      break;
  }
  return "unknown";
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
