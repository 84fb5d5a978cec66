// Claims files read with the locations of their fields, and every claim checked against the
// file's own declarations.
#include "master/report/claims_file.h"

#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "common/proto/convert.h"
#include "common/proto/message_io.h"
#include "common/proto/text_locator.h"
#include "master/neat/neat_proto.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using google::protobuf::TextFormat;

// A treatment's name, or SWEEP/NAME: a treatment of one sweep in a report of several.
bool IsTreatmentId(std::string_view id) {
  const std::size_t slash = id.find('/');
  if (slash == std::string_view::npos) return IsPlainName(id);
  return IsPlainName(id.substr(0, slash)) && IsPlainName(id.substr(slash + 1));
}

// "FILE:LINE:COLUMN: field a.b.c" for the deepest step of `path` that the file wrote.
class Locator {
 public:
  Locator(std::string_view source, const TextFormat::ParseInfoTree& tree)
      : text_(source, pb::Claims::descriptor(), tree) {}

  std::string At(FieldPath path) const {
    return text_.Nearest(path) + ": " + TextLocator::Name(path);
  }

 private:
  TextLocator text_;
};

// The checks of one claim's treatments, comparisons and shares.
Status CheckClaim(const pb::Claim& claim, int c, const std::set<std::string>& declared,
                  const Locator& where) {
  const std::string label = "claim \"" + claim.id() + "\"";
  const auto known = [&](const std::string& id, FieldPath path) -> Status {
    if (declared.contains(id)) return Status::Ok();
    return Error{where.At(path) + ": " + label + " names treatment \"" + id +
                 "\", which the file does not declare"};
  };
  const auto fail = [&](FieldPath path, const std::string& what) -> Status {
    return Error{where.At(path) + ": " + label + what};
  };
  // The treatments and threshold of a share claim, `kind` naming its field.
  const auto shares = [&](const char* kind, const auto& treatments, double min_share) -> Status {
    if (treatments.empty()) return fail({{"claim", c}, {kind}}, " names no treatment");
    for (int i = 0; i < treatments.size(); ++i) {
      if (auto ok = known(treatments[i], {{"claim", c}, {kind}, {"treatments", i}}); !ok) return ok;
    }
    if (!(min_share >= 0.0 && min_share < 1.0))
      return fail({{"claim", c}, {kind}, {"min_share"}}, ": min_share must be in [0, 1)");
    return Status::Ok();
  };
  const auto has_paper_mean = [&claim](const std::string& id) {
    return std::ranges::any_of(claim.paper(), [&](const pb::PaperFigures& f) {
      return f.treatment() == id && f.has_mean();
    });
  };
  if (claim.statement().empty())
    return Error{where.At({{"claim", c}}) + ": " + label + " has no statement"};
  if (!(claim.level() > 0.0 && claim.level() < 1.0))
    return Error{where.At({{"claim", c}, {"level"}}) + ": " + label + ": level " +
                 std::to_string(claim.level()) + " must be in (0, 1)"};
  for (int p = 0; p < claim.paper_size(); ++p) {
    if (auto ok = known(claim.paper(p).treatment(), {{"claim", c}, {"paper", p}, {"treatment"}});
        !ok)
      return ok;
  }
  if (claim.test() == pb::CLAIM_TEST_UNSPECIFIED)
    return fail({{"claim", c}, {"test"}}, ": test must be STUDENT, WELCH or MANN_WHITNEY");
  if (claim.has_margin()) {
    const pb::EquivalenceMargin& m = claim.margin();
    const FieldPath at = {{"claim", c}, {"margin"}};
    if (claim.kind_case() != pb::Claim::kComparisons)
      return fail(at, ": a margin applies to comparisons only");
    if (m.has_absolute() == m.has_share_of_paper())
      return fail(at, ": a margin is either absolute or share_of_paper, one of them");
    const double size = m.has_absolute() ? m.absolute() : m.share_of_paper();
    if (!(size > 0.0 && std::isfinite(size)))
      return fail({{"claim", c}, {"margin"}, {m.has_absolute() ? "absolute" : "share_of_paper"}},
                  ": the margin must be above 0");
    if (m.has_reference() && !m.has_share_of_paper())
      return fail({{"claim", c}, {"margin"}, {"reference"}},
                  ": reference names whose paper mean a share_of_paper is of");
    if (m.has_reference()) {
      if (auto ok = known(m.reference(), {{"claim", c}, {"margin"}, {"reference"}}); !ok) return ok;
      if (!has_paper_mean(m.reference()))
        return fail({{"claim", c}, {"margin"}, {"reference"}},
                    ": the claim's paper figures give no mean of \"" + m.reference() + "\"");
    }
  }
  if (claim.has_rescored()) {
    if (claim.kind_case() != pb::Claim::kComparisons) {
      return fail({{"claim", c}, {"rescored"}},
                  ": rescored applies to comparisons of fitness only");
    }
    if (!IsPlainName(claim.rescored().name())) {
      return fail({{"claim", c}, {"rescored"}, {"name"}},
                  ": rescored.name must be a rescore's name (letters, digits, '-', '_', '.')");
    }
  }
  switch (claim.kind_case()) {
    case pb::Claim::kComparisons: {
      const pb::Comparisons& comparisons = claim.comparisons();
      const int n = comparisons.comparison_size();
      if (n == 0)
        return Error{where.At({{"claim", c}, {"comparisons"}}) + ": " + label +
                     " compares nothing"};
      for (int i = 0; i < n; ++i) {
        const pb::TreatmentComparison& x = comparisons.comparison(i);
        const auto at = [&](const char* field) {
          return where.At({{"claim", c}, {"comparisons"}, {"comparison", i}, {field}});
        };
        if (auto ok =
                known(x.first(), {{"claim", c}, {"comparisons"}, {"comparison", i}, {"first"}});
            !ok)
          return ok;
        if (auto ok =
                known(x.second(), {{"claim", c}, {"comparisons"}, {"comparison", i}, {"second"}});
            !ok)
          return ok;
        if (x.first() == x.second())
          return Error{at("second") + ": " + label + " compares \"" + x.first() + "\" with itself"};
        if (x.expect() == pb::EXPECTATION_UNSPECIFIED)
          return Error{at("expect") + ": " + label +
                       " needs an expectation (GREATER, NOT_LESS, NO_DIFFERENCE, MEAN_GREATER)"};
        if (x.expect() == pb::NO_DIFFERENCE && !claim.has_margin())
          return Error{at("expect") + ": " + label +
                       " expects NO_DIFFERENCE without a margin: no difference can only be shown "
                       "within one (margin { absolute: M } or margin { share_of_paper: S })"};
        if (x.expect() == pb::NO_DIFFERENCE && claim.margin().has_share_of_paper() &&
            !claim.margin().has_reference() && !has_paper_mean(x.second()))
          return Error{at("second") + ": " + label +
                       ": its margin is a share of the paper's mean of \"" + x.second() +
                       "\", which the claim's paper figures do not give"};
      }
      if (comparisons.min_holding() > static_cast<std::uint32_t>(n))
        return Error{where.At({{"claim", c}, {"comparisons"}, {"min_holding"}}) + ": " + label +
                     ": min_holding " + std::to_string(comparisons.min_holding()) +
                     " is more than its " + std::to_string(n) + " comparisons"};
      if (comparisons.min_significant() > static_cast<std::uint32_t>(n))
        return Error{where.At({{"claim", c}, {"comparisons"}, {"min_significant"}}) + ": " + label +
                     ": min_significant " + std::to_string(comparisons.min_significant()) +
                     " is more than its " + std::to_string(n) + " comparisons"};
      return Status::Ok();
    }
    case pb::Claim::kLengthShare: {
      const pb::LengthShare& share = claim.length_share();
      if (auto ok = shares("length_share", share.treatments(), share.min_share()); !ok) return ok;
      if (share.segments() == 0)
        return fail({{"claim", c}, {"length_share"}, {"segments"}},
                    ": segments must be at least 1");
      if (share.paper_count() > share.paper_total())
        return fail({{"claim", c}, {"length_share"}, {"paper_count"}},
                    ": paper_count is more than paper_total");
      return Status::Ok();
    }
    case pb::Claim::kFoldCollisionShare: {
      const pb::FoldCollisionShare& share = claim.fold_collision_share();
      if (auto ok = shares("fold_collision_share", share.treatments(), share.min_share()); !ok)
        return ok;
      if (share.generations() == 0)
        return fail({{"claim", c}, {"fold_collision_share"}, {"generations"}},
                    ": generations must be at least 1");
      return Status::Ok();
    }
    case pb::Claim::KIND_NOT_SET:
      break;
  }
  return Error{where.At({{"claim", c}}) + ": " + label +
               " states no test (comparisons, length_share or fold_collision_share)"};
}

}  // namespace

Result<ClaimsPlan> ParseClaims(std::string_view text, std::string_view source) {
  ClaimsPlan plan;
  plan.source = std::string(source);
  TextFormat::ParseInfoTree tree;
  if (Status parsed = ParseTextWithLocations(text, source, &plan.claims, &tree); !parsed)
    return parsed.failure();
  const Locator where(source, tree);
  const pb::Claims& claims = plan.claims;
  if (claims.claim().empty()) return Error{std::string(source) + ": the file states no claim"};
  if (claims.correction() == pb::CORRECTION_UNSPECIFIED)
    return Error{where.At({{"correction"}}) + ": correction must be HOLM or NONE"};

  std::set<std::string> declared;
  for (int i = 0; i < claims.treatment_size(); ++i) {
    const pb::ClaimTreatment& t = claims.treatment(i);
    if (!IsTreatmentId(t.id())) {
      return Error{where.At({{"treatment", i}, {"id"}}) + ": treatment id \"" + t.id() +
                   "\" must be a name (letters, digits, '-', '_' or '.', not only dots), or "
                   "SWEEP/NAME for a report of several sweeps"};
    }
    if (!declared.insert(t.id()).second)
      return Error{where.At({{"treatment", i}, {"id"}}) + ": treatment \"" + t.id() +
                   "\" is declared more than once"};
    Result<RibbonLayout> layout = LayoutFromProto(t.ribbon());
    if (!layout)
      return Error{where.At({{"treatment", i}, {"ribbon"}}) + ": treatment \"" + t.id() +
                   "\": " + layout.error()};
    const auto field = [&](const char* name) { return where.At({{"treatment", i}, {name}}); };
    Result<FoldingConfig> folding = FoldingFromProto(t.simulation());
    if (!folding)
      return Error{field("simulation") + ": treatment \"" + t.id() + "\": " + folding.error()};
    Result<PhysicsConfig> physics = PhysicsFromProto(t.simulation());
    if (!physics)
      return Error{field("simulation") + ": treatment \"" + t.id() + "\": " + physics.error()};
    Result<NeatConfig> neat = NeatConfigFromProto(t.neat());
    if (!neat) return Error{field("neat") + ": treatment \"" + t.id() + "\": " + neat.error()};
    plan.models.push_back({*layout, *folding, *physics, *neat});
  }
  std::set<std::string> ids;
  for (int c = 0; c < claims.claim_size(); ++c) {
    const pb::Claim& claim = claims.claim(c);
    if (!IsPlainName(claim.id())) {
      return Error{where.At({{"claim", c}, {"id"}}) + ": claim id \"" + claim.id() +
                   "\" must be letters, digits, '-', '_' or '.', not only dots"};
    }
    if (!ids.insert(claim.id()).second)
      return Error{where.At({{"claim", c}, {"id"}}) + ": claim \"" + claim.id() +
                   "\" appears more than once"};
    if (auto checked = CheckClaim(claim, c, declared, where); !checked) return checked.failure();
  }
  return plan;
}

}  // namespace ribo
