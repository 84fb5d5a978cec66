// Claims about a sweep's results (ribo.v1.Claims): a claims file read and checked, then every
// claim evaluated against a sweep's report, at its final budget and at each generation before,
// so that a reader sees whether a verdict depends on the budget. Pure: text and messages in,
// messages out.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "common/ribbon/ribbon_config.h"
#include "common/sim/physics_config.h"
#include "common/util/result.h"
#include "master/neat/neat_config.h"
#include "master/sweep/sweep_plan.h"
#include "ribo/v1/claims.pb.h"
#include "ribo/v1/report.pb.h"

namespace ribo {

struct ClaimsPlan {
  ::ribo::v1::Claims claims;
  std::string source;  // The file's name, for the report.
  // What each of claims.treatment is, in order: compared with a sweep's treatments.
  struct Model {
    RibbonLayout layout;
    FoldingConfig folding;
    PhysicsConfig physics;
    NeatConfig neat;
  };
  std::vector<Model> models;
};

// Parses and checks a claims file in protobuf text format; `source` names it in errors, which
// give the line, column and field: a typo, a claim naming a treatment the file does not declare,
// or an impossible comparison (a treatment with itself, a level outside (0, 1), ...).
Result<ClaimsPlan> ParseClaims(std::string_view text, std::string_view source);

// Every claim checked against the sweep: its treatments matched (by name, else by ribbon), and
// at each generation g every run's best fitness so far up to g. Claims whose treatments the
// sweep lacks come out NOT_IN_SWEEP, naming them.
::ribo::v1::ClaimsReport CheckClaims(const ClaimsPlan& claims, const SweepPlan& plan,
                                     const ::ribo::v1::Report& report);

// "holds", "contradicted", "not significant", "not in this sweep".
std::string VerdictName(::ribo::v1::ClaimVerdict verdict);
// "60x30 > 150x30" and so on, for a comparison's expectation.
std::string DescribeComparison(const ::ribo::v1::ClaimComparisonResult& comparison);

}  // namespace ribo
