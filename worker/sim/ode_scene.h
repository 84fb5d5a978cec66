// OdeScene: the ODE objects of one simulation (world, collision space, ground, contact group),
// created together and destroyed together.
#pragma once

#include <ode/ode.h>

namespace ribo {

// Initialises ODE once per process (idempotent) and silences its informational messages;
// numerical trouble is detected from the state instead.
void EnsureOdeInitialized();

class OdeScene {
 public:
  OdeScene();
  ~OdeScene();
  OdeScene(const OdeScene&) = delete;
  OdeScene& operator=(const OdeScene&) = delete;

  dWorldID world() const { return world_; }
  dSpaceID space() const { return space_; }
  dGeomID ground() const { return ground_; }
  dJointGroupID contacts() const { return contacts_; }

 private:
  dWorldID world_;
  dSpaceID space_;
  dGeomID ground_;
  dJointGroupID contacts_;
};

}  // namespace ribo
