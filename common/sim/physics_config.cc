// Validation of physics settings.
#include "common/sim/physics_config.h"

#include <cmath>

namespace ribo {

Status ValidatePhysics(const PhysicsConfig& c) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!positive(c.density_kg_per_m3)) return Error{"density_kg_per_m3 must be > 0"};
  if (!finite(c.amplitude_rad)) return Error{"amplitude_rad must be finite"};
  if (!finite(c.angular_frequency_rad_per_step))
    return Error{"angular_frequency_rad_per_step must be finite"};
  if (!finite(c.phase_offset_rad)) return Error{"phase_offset_rad must be finite"};
  if (!(finite(c.target_limit_deg) && c.target_limit_deg >= 0))
    return Error{"target_limit_deg must be >= 0"};
  if (!(finite(c.servo_gain_per_s) && c.servo_gain_per_s >= 0))
    return Error{"servo_gain_per_s must be >= 0"};
  if (!(finite(c.max_torque_n_m) && c.max_torque_n_m >= 0))
    return Error{"max_torque_n_m must be >= 0"};
  if (!(finite(c.joint_stop_deg) && c.joint_stop_deg >= 0 && c.joint_stop_deg <= 180)) {
    return Error{"joint_stop_deg must be in [0, 180]"};
  }
  if (c.steps == 0 || c.steps > kMaxSteps)
    return Error{"steps must be in [1, " + std::to_string(kMaxSteps) + "]"};
  if (!positive(c.time_step_s)) return Error{"time_step_s must be > 0"};
  if (!finite(c.gravity_m_per_s2)) return Error{"gravity_m_per_s2 must be finite"};
  if (!(c.erp >= 0 && c.erp <= 1)) return Error{"erp must be in [0, 1]"};
  if (!(finite(c.cfm) && c.cfm >= 0)) return Error{"cfm must be >= 0"};
  if (!(c.friction_mu >= 0)) return Error{"friction_mu must be >= 0 (inf for no slip)"};
  if (!(finite(c.drop_height_m) && c.drop_height_m >= 0))
    return Error{"drop_height_m must be >= 0"};
  if (!positive(c.instability_limit_m)) return Error{"instability_limit_m must be > 0"};
  if (c.quickstep_iterations == 0 || c.quickstep_iterations > kMaxQuickstepIterations)
    return Error{"quickstep_iterations must be in [1, " + std::to_string(kMaxQuickstepIterations) +
                 "]"};
  if (c.max_contacts_per_pair == 0 || c.max_contacts_per_pair > 64) {
    return Error{"max_contacts_per_pair must be in [1, 64]"};
  }
  if (c.solver_seeds == 0 || c.solver_seeds > kMaxSolverSeeds) {
    return Error{"solver_seeds must be in [1, " + std::to_string(kMaxSolverSeeds) + "]"};
  }
  // Each seed is a whole simulation: bound the job's total steps, not only one run's.
  if (std::uint64_t{c.steps} * c.solver_seeds > kMaxSteps) {
    return Error{"steps times solver_seeds must be at most " + std::to_string(kMaxSteps)};
  }
  return ValidateTerrain(c.terrain);
}

}  // namespace ribo
