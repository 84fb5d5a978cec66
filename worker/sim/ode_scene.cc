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

OdeScene::OdeScene() {
  EnsureOdeInitialized();
  world_ = dWorldCreate();
  space_ = dHashSpaceCreate(nullptr);
  ground_ = dCreatePlane(space_, 0, 0, 1, 0);
  contacts_ = dJointGroupCreate(0);
}

OdeScene::~OdeScene() {
  dJointGroupDestroy(contacts_);
  dSpaceDestroy(space_);  // Destroys the geoms it holds.
  dWorldDestroy(world_);  // Destroys bodies and joints.
}

}  // namespace ribo
