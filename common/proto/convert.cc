// Message <-> struct conversion.
#include "common/proto/convert.h"

namespace ribo {

namespace pb = ::ribo::v1;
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

}  // namespace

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

Result<Genome> GenomeFromProto(const pb::Genome& message) {
  Genome genome;
  genome.id = message.id();
  for (const pb::NodeGene& node : message.nodes()) {
    const std::string where = "node gene " + std::to_string(node.id());
    const Result<NodeKind> kind = KindFromProto(node.kind());
    if (!kind) return kind.failure().Within(where + ": ");
    Activation activation = Activation::kIdentity;
    if (*kind == NodeKind::kHidden || *kind == NodeKind::kOutput) {
      const Result<Activation> a = ActivationFromProto(node.activation());
      if (!a) return a.failure().Within(where + ": ");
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
  switch (message.folding()) {
    case pb::AS_DESIGNED:
      layout.folding = FoldingMode::kAsDesigned;
      break;
    case pb::SELF_AVOIDING:
      layout.folding = FoldingMode::kSelfAvoiding;
      break;
    case pb::FOLDING_MODE_UNSPECIFIED:
      return Error{"ribbon.folding is unspecified"};
  }
  if (message.has_variable()) {
    layout.variable =
        LengthRange{message.variable().min_segments(), message.variable().max_segments()};
  } else if (message.has_segments()) {
    layout.segments = message.segments();
  }
  if (Status problem = ValidateLayout(layout); !problem) return problem.failure();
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
  // Set only when not the default, so that the messages of existing sweeps keep their bytes.
  if (layout.folding == FoldingMode::kSelfAvoiding) message.set_folding(pb::SELF_AVOIDING);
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
  folding.output_sigmoid_slope = message.output_sigmoid_slope();
  switch (message.fold_geometry()) {
    case pb::PERPENDICULAR:
      folding.geometry = FoldGeometry::kPerpendicular;
      break;
    case pb::DIAGONAL_CREASE:
      folding.geometry = FoldGeometry::kDiagonalCrease;
      break;
    default:
      return Error{"simulation.fold_geometry must be PERPENDICULAR or DIAGONAL_CREASE"};
  }
  switch (message.bias_input()) {
    case pb::CONSTANT:
      folding.bias_input = BiasInput::kConstant;
      break;
    case pb::ABS_POSITION:
      folding.bias_input = BiasInput::kAbsPosition;
      break;
    default:
      return Error{"simulation.bias_input must be CONSTANT or ABS_POSITION"};
  }
  if (Status problem = ValidateFolding(folding); !problem)
    return problem.failure().Within("simulation.");
  return folding;
}

void FoldingToProto(const FoldingConfig& folding, pb::SimulationSpec* message) {
  message->set_segment_length_m(folding.segment_length_m);
  message->set_segment_width_m(folding.segment_width_m);
  message->set_segment_thickness_m(folding.segment_thickness_m);
  message->set_fold_angle_deg(folding.fold_angle_deg);
  message->set_fold_threshold(folding.fold_threshold);
  message->set_overlap_tolerance_m(folding.overlap_tolerance_m);
  message->set_output_sigmoid_slope(folding.output_sigmoid_slope);
  // Set only when not the default, so that the messages of existing sweeps keep their bytes.
  if (folding.geometry == FoldGeometry::kDiagonalCrease)
    message->set_fold_geometry(pb::DIAGONAL_CREASE);
  if (folding.bias_input == BiasInput::kAbsPosition) message->set_bias_input(pb::ABS_POSITION);
}

Result<Controller> ControllerFromProto(pb::Controller controller) {
  switch (controller) {
    case pb::ANTIPHASE:
      return Controller::kAntiphase;
    case pb::CPPN_PHASE:
      return Controller::kCppnPhase;
    default:
      return Error{"must be ANTIPHASE or CPPN_PHASE"};
  }
}

pb::TrajectoryTerrain TerrainToProto(const Terrain& terrain) {
  pb::TrajectoryTerrain message;
  switch (terrain.config().kind) {
    case TerrainKind::kFlat:
      message.set_kind(pb::FLAT);
      break;
    case TerrainKind::kRough:
      message.set_kind(pb::ROUGH);
      message.set_samples_per_side(terrain.samples_per_side());
      message.set_cell_m(terrain.config().rough_cell_m);
      message.mutable_heights()->Add(terrain.heights().begin(), terrain.heights().end());
      break;
    case TerrainKind::kSteps:
      message.set_kind(pb::STEPS);
      for (const StepBox& step : terrain.steps()) {
        for (const double v : {step.x_begin, step.x_end, step.top}) message.add_steps(v);
      }
      break;
  }
  return message;
}

Result<PhysicsConfig> PhysicsFromProto(const pb::SimulationSpec& m) {
  PhysicsConfig c;
  c.density_kg_per_m3 = m.density_kg_per_m3();
  c.amplitude_rad = m.amplitude_rad();
  c.angular_frequency_rad_per_step = m.angular_frequency_rad_per_step();
  c.phase_offset_rad = m.phase_offset_rad();
  c.target_limit_deg = m.target_limit_deg();
  c.servo_gain_per_s = m.servo_gain_per_s();
  c.max_torque_n_m = m.max_torque_n_m();
  c.joint_stop_deg = m.joint_stop_deg();
  c.steps = m.steps();
  c.time_step_s = m.time_step_s();
  c.gravity_m_per_s2 = m.gravity_m_per_s2();
  c.erp = m.erp();
  c.cfm = m.cfm();
  c.friction_mu = m.friction_mu();
  c.drop_height_m = m.drop_height_m();
  c.instability_limit_m = m.instability_limit_m();
  c.quickstep_iterations = m.quickstep_iterations();
  c.max_contacts_per_pair = m.max_contacts_per_pair();
  c.ode_seed = m.ode_seed();
  switch (m.engine()) {
    case pb::FAST:
      c.engine = SimulationEngine::kFast;
      break;
    case pb::REFERENCE:
      c.engine = SimulationEngine::kReference;
      break;
    default:
      return Error{"simulation.engine must be FAST or REFERENCE"};
  }
  switch (m.part_contacts()) {
    case pb::ALL_PARTS:
      c.part_contacts = PartContacts::kAllParts;
      break;
    case pb::OVERLAPS_IGNORED:
      c.part_contacts = PartContacts::kOverlapsIgnored;
      break;
    case pb::OVERLAPS_UNPUSHED:
      c.part_contacts = PartContacts::kOverlapsUnpushed;
      break;
    case pb::NEIGHBOURS_IGNORED:
      c.part_contacts = PartContacts::kNeighboursIgnored;
      break;
    case pb::GROUND_ONLY:
      c.part_contacts = PartContacts::kGroundOnly;
      break;
    default:
      return Error{
          "simulation.part_contacts must be ALL_PARTS, OVERLAPS_IGNORED, OVERLAPS_UNPUSHED, "
          "NEIGHBOURS_IGNORED or GROUND_ONLY"};
  }
  c.solver_seeds = m.solver_seeds();
  Result<Controller> controller = ControllerFromProto(m.controller());
  if (!controller) return controller.failure().Within("simulation.controller: ");
  c.controller = *controller;
  switch (m.drive()) {
    case pb::ANGLE_TARGET:
      c.drive = Drive::kAngleTarget;
      break;
    case pb::VELOCITY_SINE:
      c.drive = Drive::kVelocitySine;
      break;
    default:
      return Error{"simulation.drive must be ANGLE_TARGET or VELOCITY_SINE"};
  }
  switch (m.terrain()) {
    case pb::FLAT:
      c.terrain.kind = TerrainKind::kFlat;
      break;
    case pb::ROUGH:
      c.terrain.kind = TerrainKind::kRough;
      break;
    case pb::STEPS:
      c.terrain.kind = TerrainKind::kSteps;
      break;
    default:
      return Error{"simulation.terrain must be FLAT, ROUGH or STEPS"};
  }
  c.terrain.rough_cell_m = m.rough_cell_m();
  c.terrain.rough_amplitude_m = m.rough_amplitude_m();
  c.terrain.rough_size_m = m.rough_size_m();
  c.terrain.rough_seed = m.rough_seed();
  c.terrain.step_rise_m = m.step_rise_m();
  c.terrain.step_tread_m = m.step_tread_m();
  c.terrain.step_count = m.step_count();
  switch (m.task()) {
    case pb::DISTANCE:
      c.task = Task::kDistance;
      break;
    case pb::DIRECTED:
      c.task = Task::kDirected;
      break;
    default:
      return Error{"simulation.task must be DISTANCE or DIRECTED"};
  }
  if (Status problem = ValidatePhysics(c); !problem) return problem.failure().Within("simulation.");
  return c;
}

pb::PartContacts PartContactsToProto(PartContacts contacts) {
  switch (contacts) {
    case PartContacts::kAllParts:
      return pb::ALL_PARTS;
    case PartContacts::kOverlapsIgnored:
      return pb::OVERLAPS_IGNORED;
    case PartContacts::kOverlapsUnpushed:
      return pb::OVERLAPS_UNPUSHED;
    case PartContacts::kNeighboursIgnored:
      return pb::NEIGHBOURS_IGNORED;
    case PartContacts::kGroundOnly:
      return pb::GROUND_ONLY;
  }
  return pb::ALL_PARTS;
}

void PhysicsToProto(const PhysicsConfig& c, pb::SimulationSpec* m) {
  m->set_density_kg_per_m3(c.density_kg_per_m3);
  m->set_amplitude_rad(c.amplitude_rad);
  m->set_angular_frequency_rad_per_step(c.angular_frequency_rad_per_step);
  m->set_phase_offset_rad(c.phase_offset_rad);
  m->set_target_limit_deg(c.target_limit_deg);
  m->set_servo_gain_per_s(c.servo_gain_per_s);
  m->set_max_torque_n_m(c.max_torque_n_m);
  m->set_joint_stop_deg(c.joint_stop_deg);
  m->set_steps(c.steps);
  m->set_time_step_s(c.time_step_s);
  m->set_gravity_m_per_s2(c.gravity_m_per_s2);
  m->set_erp(c.erp);
  m->set_cfm(c.cfm);
  m->set_friction_mu(c.friction_mu);
  m->set_drop_height_m(c.drop_height_m);
  m->set_instability_limit_m(c.instability_limit_m);
  m->set_quickstep_iterations(c.quickstep_iterations);
  m->set_max_contacts_per_pair(c.max_contacts_per_pair);
  m->set_ode_seed(c.ode_seed);
  m->set_engine(c.engine == SimulationEngine::kReference ? pb::REFERENCE : pb::FAST);
  m->set_controller(c.controller == Controller::kCppnPhase ? pb::CPPN_PHASE : pb::ANTIPHASE);
  // Set only when not the default, so that the messages of existing sweeps keep their bytes.
  if (c.drive == Drive::kVelocitySine) m->set_drive(pb::VELOCITY_SINE);
  if (c.part_contacts != PartContacts::kOverlapsUnpushed)
    m->set_part_contacts(PartContactsToProto(c.part_contacts));
  if (c.solver_seeds != 1) m->set_solver_seeds(c.solver_seeds);
  m->set_terrain(c.terrain.kind == TerrainKind::kRough   ? pb::ROUGH
                 : c.terrain.kind == TerrainKind::kSteps ? pb::STEPS
                                                         : pb::FLAT);
  m->set_rough_cell_m(c.terrain.rough_cell_m);
  m->set_rough_amplitude_m(c.terrain.rough_amplitude_m);
  m->set_rough_size_m(c.terrain.rough_size_m);
  m->set_rough_seed(c.terrain.rough_seed);
  m->set_step_rise_m(c.terrain.step_rise_m);
  m->set_step_tread_m(c.terrain.step_tread_m);
  m->set_step_count(c.terrain.step_count);
  m->set_task(c.task == Task::kDirected ? pb::DIRECTED : pb::DISTANCE);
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
                                   const std::optional<SegmentPair>& collision,
                                   const std::vector<Fallback>& fallbacks) {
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
  for (const Fallback& fallback : fallbacks) {
    pb::FoldFallback& out = *message.add_fallback();
    out.set_position(fallback.position);
    out.set_wanted(std::string(1, FoldChar(fallback.wanted)));
    out.set_taken(std::string(1, FoldChar(fallback.taken)));
  }
  return message;
}

}  // namespace ribo
