// The contacts of one step: which geoms touch, found by the reference engine's hash space or by
// the fast engine's broad phase, become ODE contact joints under the contact rule (docs/model.md
// "Collisions", "Engines").
#pragma once

#include <ode/ode.h>

#include <cstdint>
#include <utility>
#include <vector>

#include "common/sim/physics_config.h"
#include "worker/sim/body_plan.h"
#include "worker/sim/broad_phase.h"
#include "worker/sim/contact_rule.h"
#include "worker/sim/ode_terrain.h"

namespace ribo {

// Turns the touching points of two geoms into contact joints for this step, and counts them.
// Geom user data points at the geom's PartBox; the ground and the terrain carry none.
class ContactMaker {
 public:
  ContactMaker(dWorldID world, dJointGroupID group, const PhysicsConfig& physics);

  // `kind` is kFull or kUnpushed; contacts with the scenery are always full.
  void Touch(dGeomID a, dGeomID b, PairContact kind = PairContact::kFull);

  // Contact joints made so far, with scenery and between parts.
  std::uint64_t scenery() const { return scenery_; }
  std::uint64_t between_parts() const { return between_parts_; }

 private:
  dWorldID world_;
  dJointGroupID group_;
  const PhysicsConfig& physics_;
  std::vector<dContact> buffer_;  // Reused: dCollide fills the geometry, Touch the surface.
  std::uint64_t scenery_ = 0;
  std::uint64_t between_parts_ = 0;
};

// The reference engine's contact search: every pair ODE's hash space proposes, within the rule.
class SpaceContacts {
 public:
  // `rule` must outlive this.
  SpaceContacts(dSpaceID space, const ContactRule& rule) : space_(space), rule_(rule) {}

  void Collide(ContactMaker& contacts);

 private:
  dSpaceID space_;
  const ContactRule& rule_;
};

// The fast engine's contact search: the bounds of every geom, then the broad phase's candidates
// with the ground, the terrain and each other.
class BroadPhaseContacts {
 public:
  // `boxes` and `geoms` by box, and the rule made from the boxes; they must outlive this.
  BroadPhaseContacts(const std::vector<PartBox>& boxes, const std::vector<dGeomID>& geoms,
                     dGeomID ground, const OdeTerrain& terrain, const ContactRule& rule);

  void Collide(ContactMaker& contacts);

 private:
  BroadPhase broad_;
  const std::vector<PartBox>& boxes_;
  const ContactRule& rule_;
  const std::vector<dGeomID>& geoms_;
  dGeomID ground_;
  const OdeTerrain& terrain_;
  std::vector<dGeomID> near_;  // Scratch: the terrain geoms near one box.
  std::vector<Aabb> bounds_;
  std::vector<std::uint32_t> grounded_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_;
};

}  // namespace ribo
