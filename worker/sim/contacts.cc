#include "worker/sim/contacts.h"

namespace ribo {
namespace {

const PartBox& BoxOf(dGeomID geom) { return *static_cast<const PartBox*>(dGeomGetData(geom)); }
bool IsScenery(dGeomID geom) { return dGeomGetData(geom) == nullptr; }

struct SpaceCallbackContext {
  ContactMaker* contacts;
  const ContactRule* rule;
};

void NearCallback(void* data, dGeomID a, dGeomID b) {
  const auto& ctx = *static_cast<const SpaceCallbackContext*>(data);
  // The ground, and any terrain geom: they touch the robot's boxes, never each other.
  if (IsScenery(a) && IsScenery(b)) return;
  if (IsScenery(a) || IsScenery(b)) {
    ctx.contacts->Touch(a, b);
    return;
  }
  const PairContact kind = ctx.rule->Between(BoxOf(a), BoxOf(b));
  if (kind != PairContact::kNone) ctx.contacts->Touch(a, b, kind);
}

}  // namespace

ContactMaker::ContactMaker(dWorldID world, dJointGroupID group, const PhysicsConfig& physics)
    : world_(world), group_(group), physics_(physics), buffer_(physics.max_contacts_per_pair) {}

void ContactMaker::Touch(dGeomID a, dGeomID b, PairContact kind) {
  const int n =
      dCollide(a, b, static_cast<int>(buffer_.size()), &buffer_[0].geom, sizeof(dContact));
  if (n == 0) return;  // Most pairs the broad phase passes do not touch.
  const dBodyID body_a = dGeomGetBody(a);
  const dBodyID body_b = dGeomGetBody(b);
  (IsScenery(a) || IsScenery(b) ? scenery_ : between_parts_) += static_cast<std::uint64_t>(n);
  for (int c = 0; c < n; ++c) {
    dContact& contact = buffer_[static_cast<std::size_t>(c)];
    contact.surface.mode = 0;
    contact.surface.mu = physics_.friction_mu;
    if (kind == PairContact::kUnpushed) {
      // No error correction: the constraint keeps the pair from going deeper (and friction
      // holds it) but adds no velocity to undo the penetration it started with.
      contact.surface.mode = dContactSoftERP;
      contact.surface.soft_erp = 0.0;
    }
    const dJointID joint = dJointCreateContact(world_, group_, &contact);
    dJointAttach(joint, body_a, body_b);
  }
}

void SpaceContacts::Collide(ContactMaker& contacts) {
  SpaceCallbackContext context{&contacts, &rule_};
  dSpaceCollide(space_, &context, &NearCallback);
}

BroadPhaseContacts::BroadPhaseContacts(const std::vector<PartBox>& boxes,
                                       const std::vector<dGeomID>& geoms, dGeomID ground,
                                       const OdeTerrain& terrain, const ContactRule& rule)
    : broad_(boxes, rule),
      boxes_(boxes),
      rule_(rule),
      geoms_(geoms),
      ground_(ground),
      terrain_(terrain),
      bounds_(geoms.size()) {
  grounded_.reserve(geoms.size());
}

void BroadPhaseContacts::Collide(ContactMaker& contacts) {
  for (std::size_t i = 0; i < geoms_.size(); ++i) dGeomGetAABB(geoms_[i], bounds_[i].data());
  broad_.FindGrounded(bounds_, 0.0, &grounded_);
  for (std::uint32_t i : grounded_) contacts.Touch(geoms_[i], ground_);
  if (!terrain_.empty()) {
    for (std::size_t i = 0; i < geoms_.size(); ++i) {
      near_.clear();
      terrain_.Near(bounds_[i], &near_);
      for (dGeomID scenery : near_) contacts.Touch(geoms_[i], scenery);
    }
  }
  broad_.FindPairs(bounds_, &pairs_);
  for (const auto& [i, j] : pairs_) {
    contacts.Touch(geoms_[i], geoms_[j], rule_.Between(boxes_[i], boxes_[j]));
  }
}

}  // namespace ribo
