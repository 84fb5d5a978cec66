// Message <-> struct conversion.
#include "common/proto/convert.h"

namespace ribo {
namespace {

Result<Activation> ActivationFromProto(pb::Activation a) {
  switch (a) {
    case pb::IDENTITY:
      return Activation::kIdentity;
    case pb::SIGMOID:
      return Activation::kSigmoid;
    case pb::GAUSSIAN:
      return Activation::kGaussian;
    case pb::ABS:
      return Activation::kAbs;
    case pb::COS:
      return Activation::kCos;
    case pb::SIN:
      return Activation::kSin;
    case pb::BIPOLAR_SIGMOID:
      return Activation::kBipolarSigmoid;
    case pb::ACTIVATION_UNSPECIFIED:
      break;
  }
  return Error{"activation is unspecified"};
}

pb::Activation ActivationToProto(Activation a) {
  switch (a) {
    case Activation::kIdentity:
      return pb::IDENTITY;
    case Activation::kSigmoid:
      return pb::SIGMOID;
    case Activation::kGaussian:
      return pb::GAUSSIAN;
    case Activation::kAbs:
      return pb::ABS;
    case Activation::kCos:
      return pb::COS;
    case Activation::kSin:
      return pb::SIN;
    case Activation::kBipolarSigmoid:
      return pb::BIPOLAR_SIGMOID;
  }
  return pb::ACTIVATION_UNSPECIFIED;
}

Result<NodeKind> KindFromProto(pb::NodeKind k) {
  switch (k) {
    case pb::INPUT:
      return NodeKind::kInput;
    case pb::BIAS:
      return NodeKind::kBias;
    case pb::HIDDEN:
      return NodeKind::kHidden;
    case pb::OUTPUT:
      return NodeKind::kOutput;
    case pb::NODE_KIND_UNSPECIFIED:
      break;
  }
  return Error{"kind is unspecified"};
}

pb::NodeKind KindToProto(NodeKind k) {
  switch (k) {
    case NodeKind::kInput:
      return pb::INPUT;
    case NodeKind::kBias:
      return pb::BIAS;
    case NodeKind::kHidden:
      return pb::HIDDEN;
    case NodeKind::kOutput:
      return pb::OUTPUT;
  }
  return pb::NODE_KIND_UNSPECIFIED;
}

}  // namespace

Result<Genome> GenomeFromProto(const pb::Genome& message) {
  Genome genome;
  genome.id = message.id();
  for (const pb::NodeGene& node : message.nodes()) {
    const std::string where = "node gene " + std::to_string(node.id());
    const Result<NodeKind> kind = KindFromProto(node.kind());
    if (!kind) return Error{where + ": " + kind.error()};
    Activation activation = Activation::kIdentity;
    if (*kind == NodeKind::kHidden || *kind == NodeKind::kOutput) {
      const Result<Activation> a = ActivationFromProto(node.activation());
      if (!a) return Error{where + ": " + a.error()};
      activation = *a;
    }
    genome.nodes.push_back(NodeGene{node.id(), *kind, activation});
  }
  for (const pb::ConnectionGene& c : message.connections()) {
    genome.connections.push_back(
        ConnectionGene{c.innovation(), c.from_node(), c.to_node(), c.weight(), c.enabled()});
  }
  return genome;
}

pb::Genome GenomeToProto(const Genome& genome) {
  pb::Genome message;
  GenomeToProto(genome, &message);
  return message;
}

void GenomeToProto(const Genome& genome, pb::Genome* message) {
  message->Clear();
  message->set_id(genome.id);
  message->mutable_nodes()->Reserve(static_cast<int>(genome.nodes.size()));
  message->mutable_connections()->Reserve(static_cast<int>(genome.connections.size()));
  for (const NodeGene& node : genome.nodes) {
    pb::NodeGene* out = message->add_nodes();
    out->set_id(node.id);
    out->set_kind(KindToProto(node.kind));
    out->set_activation(ActivationToProto(node.activation));
  }
  for (const ConnectionGene& c : genome.connections) {
    pb::ConnectionGene* out = message->add_connections();
    out->set_innovation(c.innovation);
    out->set_from_node(c.from);
    out->set_to_node(c.to);
    out->set_weight(c.weight);
    out->set_enabled(c.enabled);
  }
}

Result<RibbonLayout> LayoutFromProto(const pb::RibbonSpec& message) {
  RibbonLayout layout;
  layout.motor_spacing = message.motor_spacing();
  switch (message.collision_mode()) {
    case pb::COLLISIONS_ON:
      layout.collisions = CollisionMode::kOn;
      break;
    case pb::COLLISIONS_OFF:
      layout.collisions = CollisionMode::kOff;
      break;
    case pb::COLLISION_MODE_UNSPECIFIED:
      return Error{"ribbon.collision_mode is unspecified"};
  }
  if (message.has_variable()) {
    layout.variable =
        LengthRange{message.variable().min_segments(), message.variable().max_segments()};
  } else if (message.has_segments()) {
    layout.segments = message.segments();
  }
  if (auto problem = ValidateLayout(layout)) return Error{*problem};
  return layout;
}

pb::RibbonSpec LayoutToProto(const RibbonLayout& layout) {
  pb::RibbonSpec message;
  if (layout.variable) {
    message.mutable_variable()->set_min_segments(layout.variable->min_segments);
    message.mutable_variable()->set_max_segments(layout.variable->max_segments);
  } else {
    message.set_segments(layout.segments);
  }
  message.set_motor_spacing(layout.motor_spacing);
  message.set_collision_mode(layout.collisions == CollisionMode::kOn ? pb::COLLISIONS_ON
                                                                     : pb::COLLISIONS_OFF);
  return message;
}

Result<FoldingConfig> FoldingFromProto(const pb::SimulationSpec& message) {
  FoldingConfig folding;
  folding.segment_length_m = message.segment_length_m();
  folding.segment_width_m = message.segment_width_m();
  folding.segment_thickness_m = message.segment_thickness_m();
  folding.fold_angle_deg = message.fold_angle_deg();
  folding.fold_threshold = message.fold_threshold();
  folding.overlap_tolerance_m = message.overlap_tolerance_m();
  if (auto problem = ValidateFolding(folding)) return Error{"simulation." + *problem};
  return folding;
}

pb::Vec3 Vec3ToProto(const Eigen::Vector3d& v) {
  pb::Vec3 message;
  message.set_x(v.x());
  message.set_y(v.y());
  message.set_z(v.z());
  return message;
}

pb::SegmentPair SegmentPairToProto(const SegmentPair& pair, std::uint32_t motor_spacing) {
  pb::SegmentPair message;
  message.set_first_segment(pair.first);
  message.set_second_segment(pair.second);
  message.set_first_part(pair.first / motor_spacing);
  message.set_second_part(pair.second / motor_spacing);
  return message;
}

pb::FoldedRobot FoldedRobotToProto(const FoldPattern& pattern, const FoldedRibbon& ribbon,
                                   const std::optional<SegmentPair>& collision) {
  pb::FoldedRobot message;
  message.set_fold_pattern(FormatFoldPattern(pattern));
  message.set_segments(static_cast<std::uint32_t>(ribbon.segments.size()));
  message.set_motor_spacing(ribbon.motor_spacing);
  for (std::uint32_t s = 0; s < ribbon.segments.size(); ++s) {
    const SegmentBox& box = ribbon.segments[s];
    pb::SegmentPlacement* out = message.add_segment();
    out->set_index(s);
    out->set_part(box.part);
    *out->mutable_center() = Vec3ToProto(box.center);
    *out->mutable_feed_axis() = Vec3ToProto(box.axes.col(0));
    *out->mutable_width_axis() = Vec3ToProto(box.axes.col(1));
    *out->mutable_normal_axis() = Vec3ToProto(box.axes.col(2));
    *out->mutable_half_extents_m() = Vec3ToProto(ribbon.half_extents);
  }
  for (std::uint32_t j = 0; j < ribbon.motors.size(); ++j) {
    const Motor& motor = ribbon.motors[j];
    pb::MotorPlacement* out = message.add_motor();
    out->set_index(j);
    out->set_boundary(motor.boundary);
    *out->mutable_anchor() = Vec3ToProto(motor.anchor);
    *out->mutable_axis() = Vec3ToProto(motor.axis);
  }
  message.set_fold_collision(collision.has_value());
  if (collision)
    *message.mutable_first_collision() = SegmentPairToProto(*collision, ribbon.motor_spacing);
  return message;
}

}  // namespace ribo
