// The physics checks of a sweep in its report: each rescore's CSV (`ribo-master rescore`,
// DIR/rescore/NAME.csv) read back, summarised per treatment, and attached to each run's
// result so that claims can be tested on it. Pure: text in, messages out.
#pragma once

#include <string>
#include <string_view>

#include "common/util/result.h"
#include "ribo/v1/report.pb.h"

namespace ribo {

// Adds the rescore `name` (its CSV `csv`, from `source`; its settings file's text) to `report`:
// a PhysicsCheck, and a RescoredRun on every run it checked. The CSV's treatments are named
// `treatment_prefix` + their name in the report (a report of several sweeps: "SWEEP/"). A check
// of that name already in the report (another sweep's rescore) gains these treatments, if its
// settings are the same. Fails, naming the source and line, on a CSV that is not a rescore's or
// names a treatment or run the report lacks, and on a check of that name with other settings.
Status AddPhysicsCheck(const std::string& name, std::string_view csv, std::string_view source,
                       const std::string& settings, ::ribo::v1::Report* report,
                       const std::string& treatment_prefix = "");

}  // namespace ribo
