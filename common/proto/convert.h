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

// Fails on a node kind left unspecified, or on a hidden or output node without an activation.
Result<Genome> GenomeFromProto(const ::ribo::v1::Genome& message);
::ribo::v1::Genome GenomeToProto(const Genome& genome);
// The same into `message` (cleared first), which may live on an arena.
void GenomeToProto(const Genome& genome, ::ribo::v1::Genome* message);
// The schema's values of a node's activation and kind.
::ribo::v1::Activation ActivationToProto(Activation activation);
::ribo::v1::NodeKind KindToProto(NodeKind kind);

// Unset fields take their schema defaults; the result is validated (ValidateLayout).
Result<RibbonLayout> LayoutFromProto(const ::ribo::v1::RibbonSpec& message);
::ribo::v1::RibbonSpec LayoutToProto(const RibbonLayout& layout);

// The folding fields of a simulation spec, validated (ValidateFolding).
Result<FoldingConfig> FoldingFromProto(const ::ribo::v1::SimulationSpec& message);
void FoldingToProto(const FoldingConfig& folding, ::ribo::v1::SimulationSpec* message);

// The physics fields of a simulation spec, validated (ValidatePhysics); unset fields take the
// schema defaults.
Result<PhysicsConfig> PhysicsFromProto(const ::ribo::v1::SimulationSpec& message);
void PhysicsToProto(const PhysicsConfig& config, ::ribo::v1::SimulationSpec* message);
::ribo::v1::PartContacts PartContactsToProto(PartContacts contacts);
Result<Controller> ControllerFromProto(::ribo::v1::Controller controller);

// The terrain's shape, for viewers of a replay.
::ribo::v1::TrajectoryTerrain TerrainToProto(const Terrain& terrain);

::ribo::v1::Vec3 Vec3ToProto(const Eigen::Vector3d& v);

::ribo::v1::SegmentPair SegmentPairToProto(const SegmentPair& pair, std::uint32_t motor_spacing);

// The folded geometry with the collision verdict, as `ribo-worker fold` prints it, and where
// self-avoiding folding did not take the most desired fold.
::ribo::v1::FoldedRobot FoldedRobotToProto(const FoldPattern& pattern, const FoldedRibbon& ribbon,
                                           const std::optional<SegmentPair>& collision,
                                           const std::vector<Fallback>& fallbacks = {});

}  // namespace ribo
