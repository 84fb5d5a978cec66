// Claims about a sweep's results (ribo.v1.Claims), each evaluated against a sweep's report at
// its final budget and at each generation before, so that a reader sees whether a verdict
// depends on the budget. The file is read by claims_file.h. Pure: messages in, messages out.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "master/report/claims_file.h"
#include "master/sweep/sweep_plan.h"
#include "ribo/v1/claims.pb.h"
#include "ribo/v1/report.pb.h"

namespace ribo {

// Every claim checked against the sweep: its treatments matched (by name, else by ribbon), and
// at each generation g every run's best fitness so far up to g. Claims whose treatments the
// sweep lacks come out NOT_IN_SWEEP, naming them.
::ribo::v1::ClaimsReport CheckClaims(const ClaimsPlan& plan, const SweepPlan& sweep,
                                     const ::ribo::v1::Report& report);

// "holds", "contradicted", "not significant", "not in this sweep".
std::string VerdictName(::ribo::v1::ClaimVerdict verdict);
// A comparison's verdict as its expectation reads: a claim of no difference is "equivalent",
// "different" or "inconclusive"; others as VerdictName.
std::string ComparisonVerdictName(const ::ribo::v1::ClaimComparisonResult& comparison);
// "60x30 > 150x30" and so on, for a comparison's expectation.
std::string DescribeComparison(const ::ribo::v1::ClaimComparisonResult& comparison);

}  // namespace ribo
