// Bodies, motors and poses into a Trajectory message.
#include "worker/replay/trajectory_recorder.h"

#include <utility>

namespace ribo {
namespace pb = ::ribo::v1;
namespace {

void AddAll(const Eigen::Vector3d& v, google::protobuf::RepeatedField<double>* out) {
  for (int i = 0; i < 3; ++i) out->Add(v[i]);
}

}  // namespace

TrajectoryRecorder::TrajectoryRecorder(std::uint32_t every_steps) : every_steps_(every_steps) {}

void TrajectoryRecorder::Built(const BuiltRobot& robot) {
  for (const PartBox& box : robot.boxes) {
    while (trajectory_.bodies_size() <= static_cast<int>(box.part)) trajectory_.add_bodies();
    pb::TrajectoryBox& out = *trajectory_.mutable_bodies(static_cast<int>(box.part))->add_boxes();
    AddAll(box.center, out.mutable_center());
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) out.add_rotation(box.axes(r, c));
    }
    AddAll(2.0 * box.half_extents, out.mutable_size());
    out.set_first_segment(box.first_segment);
    out.set_last_segment(box.last_segment);
  }
  for (const BuiltHinge& hinge : robot.hinges) {
    pb::TrajectoryMotor& out = *trajectory_.add_motors();
    out.set_first_body(hinge.first_body);
    out.set_second_body(hinge.second_body);
    AddAll(hinge.first_anchor, out.mutable_first_anchor());
    AddAll(hinge.second_anchor, out.mutable_second_anchor());
    AddAll(hinge.axis, out.mutable_axis());
  }
}

void TrajectoryRecorder::Stepped(std::uint32_t step, const std::vector<BodyPose>& poses) {
  last_step_ = step;
  last_recorded_ = step % every_steps_ == 0;
  if (last_recorded_) {
    Record(step, poses);
  } else {
    last_poses_ = poses;
  }
}

void TrajectoryRecorder::Record(std::uint32_t step, const std::vector<BodyPose>& poses) {
  pb::TrajectoryFrame& frame = *trajectory_.add_frames();
  frame.set_step(step);
  frame.mutable_poses()->Reserve(static_cast<int>(7 * poses.size()));
  for (const BodyPose& pose : poses) {
    AddAll(pose.position, frame.mutable_poses());
    for (double q : pose.quaternion) frame.add_poses(q);
  }
}

pb::Trajectory TrajectoryRecorder::Finish(const pb::EvaluationResult& result,
                                          double time_step_s) && {
  if (!last_recorded_ && !last_poses_.empty()) Record(last_step_, last_poses_);
  *trajectory_.mutable_result() = result;
  trajectory_.set_every_steps(every_steps_);
  trajectory_.set_time_step_s(time_step_s);
  return std::move(trajectory_);
}

}  // namespace ribo
