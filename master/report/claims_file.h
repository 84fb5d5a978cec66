// A claims file (ribo.v1.Claims) read and checked: every treatment it declares turned into the
// model it names, every claim checked against those declarations. Errors give the file, line,
// column and field. Pure: text in, a plan out.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "common/ribbon/ribbon_config.h"
#include "common/sim/physics_config.h"
#include "common/util/result.h"
#include "master/neat/neat_config.h"
#include "ribo/v1/claims.pb.h"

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

}  // namespace ribo
