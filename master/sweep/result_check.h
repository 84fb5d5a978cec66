// Whether a worker's result could be the true answer to a job: the one rule, for a sweep's jobs
// and a rescore's. A result that cannot be is dropped and its job sent to another worker. Pure.
#pragma once

#include <string>

#include "common/ribbon/ribbon_config.h"
#include "common/util/result.h"
#include "ribo/v1/ribo.pb.h"

namespace ribo {

// Why `result` cannot answer a job on `layout` whose simulation has `instability_limit_m`: a
// fitness or centre of mass beyond what the simulation can produce, an unknown status, a fold
// collision without a fold check, a length or motor count the ribbon cannot have, or a fold
// pattern other than `pattern` (any legal one of its length when `pattern` is empty). OK when
// it could be; INVALID_INPUT results say nothing of a robot and always could.
Status ImplausibleResult(const ::ribo::v1::EvaluationResult& result, const RibbonLayout& layout,
                         double instability_limit_m, const std::string& pattern);

}  // namespace ribo
