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
// a PhysicsCheck, and a RescoredRun on every run it checked. Fails, naming the source and line,
// on a CSV that is not a rescore's or names a treatment or run the report lacks.
Status AddPhysicsCheck(const std::string& name, std::string_view csv, std::string_view source,
                       const std::string& settings, ::ribo::v1::Report* report);

}  // namespace ribo
