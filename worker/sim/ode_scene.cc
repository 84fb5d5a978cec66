// ODE initialisation and the lifetime of a scene.
#include "worker/sim/ode_scene.h"

#include <cstdarg>

namespace ribo {
namespace {
void IgnoreOdeMessage(int /*num*/, const char* /*msg*/, va_list /*ap*/) {}
}  // namespace

void EnsureOdeInitialized() {
  static const bool initialized = [] {
    dInitODE2(0);
    dAllocateODEDataForThread(dAllocateMaskAll);
    dSetMessageHandler(&IgnoreOdeMessage);
    return true;
  }();
  (void)initialized;
}

OdeScene::OdeScene(bool with_space) {
  EnsureOdeInitialized();
  world_ = dWorldCreate();
  space_ = with_space ? dHashSpaceCreate(nullptr) : nullptr;
  ground_ = dCreatePlane(space_, 0, 0, 1, 0);
  if (!space_) standalone_.push_back(ground_);
  contacts_ = dJointGroupCreate(0);
}

dGeomID OdeScene::AddBox(double lx, double ly, double lz) {
  const dGeomID box = dCreateBox(space_, lx, ly, lz);
  if (!space_) standalone_.push_back(box);
  return box;
}

OdeScene::~OdeScene() {
  dJointGroupDestroy(contacts_);
  for (dGeomID geom : standalone_) dGeomDestroy(geom);
  if (space_) dSpaceDestroy(space_);  // Destroys the geoms it holds.
  dWorldDestroy(world_);              // Destroys bodies and joints.
}

}  // namespace ribo
