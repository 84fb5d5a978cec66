// Conversion between the schema's messages (proto/ribo/v1) and the plain structs of common/.
// Messages from outside are checked here, once, where bytes become values.
#pragma once

#include <Eigen/Core>

#include "common/cppn/genome.h"
#include "common/ribbon/fold_collision.h"
#include "common/ribbon/geometry.h"
#include "common/ribbon/ribbon_config.h"
#include "common/ribbon/self_avoiding.h"
#include "common/sim/physics_config.h"
#include "common/sim/terrain.h"
#include "common/util/result.h"
#include "ribo/v1/ribo.pb.h"

namespace ribo {

namespace pb = ::ribo::v1;

// Fails on a node kind left unspecified, or on a hidden or output node without an activation.
Result<Genome> GenomeFromProto(const pb::Genome& message);
pb::Genome GenomeToProto(const Genome& genome);
// The same into `message` (cleared first), which may live on an arena.
void GenomeToProto(const Genome& genome, pb::Genome* message);
// The schema's values of a node's activation and kind.
pb::Activation ActivationToProto(Activation activation);
pb::NodeKind KindToProto(NodeKind kind);

// Unset fields take their schema defaults; the result is validated (ValidateLayout).
Result<RibbonLayout> LayoutFromProto(const pb::RibbonSpec& message);
pb::RibbonSpec LayoutToProto(const RibbonLayout& layout);

// The folding fields of a simulation spec, validated (ValidateFolding).
Result<FoldingConfig> FoldingFromProto(const pb::SimulationSpec& message);
void FoldingToProto(const FoldingConfig& folding, pb::SimulationSpec* message);

// The physics fields of a simulation spec, validated (ValidatePhysics); unset fields take the
// schema defaults.
Result<PhysicsConfig> PhysicsFromProto(const pb::SimulationSpec& message);
void PhysicsToProto(const PhysicsConfig& config, pb::SimulationSpec* message);
pb::PartContacts PartContactsToProto(PartContacts contacts);
Result<Controller> ControllerFromProto(pb::Controller controller);

// The terrain's shape, for viewers of a replay.
pb::TrajectoryTerrain TerrainToProto(const Terrain& terrain);

pb::Vec3 Vec3ToProto(const Eigen::Vector3d& v);

pb::SegmentPair SegmentPairToProto(const SegmentPair& pair, std::uint32_t motor_spacing);

// The folded geometry with the collision verdict, as `ribo-worker fold` prints it, and where
// self-avoiding folding did not take the most desired fold.
pb::FoldedRobot FoldedRobotToProto(const FoldPattern& pattern, const FoldedRibbon& ribbon,
                                   const std::optional<SegmentPair>& collision,
                                   const std::vector<Fallback>& fallbacks = {});

}  // namespace ribo
