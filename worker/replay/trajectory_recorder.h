// TrajectoryRecorder: a StepObserver that keeps the robot's bodies and every N-th pose of a
// simulation, for `ribo-worker replay` (`ribo.v1.Trajectory`).
#pragma once

#include <cstdint>
#include <vector>

#include "ribo/v1/ribo.pb.h"
#include "worker/sim/simulate.h"

namespace ribo {

class TrajectoryRecorder : public StepObserver {
 public:
  // Records step 0, every `every_steps`-th step and the last step seen. REQUIRES: every_steps > 0.
  explicit TrajectoryRecorder(std::uint32_t every_steps);

  void Built(const BuiltRobot& robot) override;
  void Stepped(std::uint32_t step, const std::vector<BodyPose>& poses) override;

  // The trajectory with `result` as its outcome. Appends the last step seen if it was not on the
  // grid. Call once, after the evaluation.
  ::ribo::v1::Trajectory Finish(const ::ribo::v1::EvaluationResult& result, double time_step_s) &&;

 private:
  void Record(std::uint32_t step, const std::vector<BodyPose>& poses);

  std::uint32_t every_steps_;
  ::ribo::v1::Trajectory trajectory_;
  std::uint32_t last_step_ = 0;
  std::vector<BodyPose> last_poses_;  // Of the last step seen, recorded or not.
  bool last_recorded_ = false;
};

}  // namespace ribo
