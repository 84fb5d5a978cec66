// BuildReport: a sweep's plan and run checkpoints, turned into the numbers of its report
// (ribo.v1.Report): final best fitness per treatment, fitness curves, pairwise t-tests,
// collision contrasts, chosen lengths, and each run's best robot as folded. Pure.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "master/report/statistics.h"
#include "master/sweep/sweep_plan.h"
#include "ribo/v1/report.pb.h"
#include "ribo/v1/sweep.pb.h"

namespace ribo {

// `checkpoints` by run index (SweepPlan::runs); runs without one are left out of the figures.
::ribo::v1::Report BuildReport(
    const SweepPlan& plan, const std::map<std::uint32_t, ::ribo::v1::RunCheckpoint>& checkpoints);

// For a sweep not done: "in progress: G of T run-generations written, N of M runs finished";
// nothing once every planned run has finished. The page heads with it; the terminal warns.
std::optional<std::string> InProgress(const ::ribo::v1::Report& report);

// A summary as the report writes it.
void SummaryToProto(const SampleSummary& summary, ::ribo::v1::SampleSummary* out);

// The treatment of that name, or null.
const ::ribo::v1::TreatmentResult* FindTreatment(const ::ribo::v1::Report& report,
                                                 const std::string& name);

}  // namespace ribo
