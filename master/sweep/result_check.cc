// The plausibility of a worker's result.
#include "master/sweep/result_check.h"

#include <cmath>

#include "common/ribbon/fold_pattern.h"

namespace ribo {

namespace pb = ::ribo::v1;

Status ImplausibleResult(const pb::EvaluationResult& result, const RibbonLayout& layout,
                         double instability_limit_m, const std::string& pattern) {
  switch (result.status()) {
    case pb::OK: {
      // Eq. (1) is at most a displacement of the centre of mass, and the simulation stops any
      // body beyond the instability limit.
      const double bound = 3.0 * instability_limit_m;
      if (!std::isfinite(result.fitness()) || std::fabs(result.fitness()) > bound) {
        return Error{"fitness " + std::to_string(result.fitness()) +
                     " is impossible (|F| <= " + std::to_string(bound) + ")"};
      }
      for (const pb::Vec3* com : {&result.start_center_of_mass(), &result.end_center_of_mass()}) {
        for (const double coordinate : {com->x(), com->y(), com->z()}) {
          if (!(std::fabs(coordinate) <= bound))
            return Error{"a centre of mass beyond the instability limit"};
        }
      }
      break;
    }
    case pb::FOLD_COLLISION:
      if (layout.collisions == CollisionMode::kOff)
        return Error{"a fold collision, but the treatment has no fold check"};
      break;
    case pb::UNSTABLE:
    case pb::INVALID_INPUT:
      break;
    default:
      return Error{"status " + std::to_string(static_cast<int>(result.status())) + " is unknown"};
  }
  if (result.status() == pb::INVALID_INPUT) return Status::Ok();  // Says nothing of a robot.
  const std::uint32_t segments = result.segments();
  const bool length_fits = layout.variable ? segments >= layout.variable->min_segments &&
                                                 segments <= layout.variable->max_segments &&
                                                 segments % layout.motor_spacing == 0
                                           : segments == layout.segments;
  if (!length_fits) {
    return Error{std::to_string(segments) + " segments do not fit the treatment's ribbon"};
  }
  if (result.motors() != MotorCount(segments, layout.motor_spacing)) {
    return Error{std::to_string(result.motors()) + " motors on " + std::to_string(segments) +
                 " segments"};
  }
  if (!pattern.empty()) {
    if (result.fold_pattern() != pattern) return Error{"a fold pattern other than the job's"};
  } else if (!ParseFoldPattern(result.fold_pattern(), layout.motor_spacing) ||
             result.fold_pattern().size() != segments) {
    return Error{"a fold pattern that is not one of " + std::to_string(segments) + " segments"};
  }
  return Status::Ok();
}

}  // namespace ribo
