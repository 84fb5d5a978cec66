// OdeScene: the ODE objects of one simulation (world, optional collision space, ground, contact
// group, geoms), created together and destroyed together.
#pragma once

#include <ode/ode.h>

#include <vector>

namespace ribo {

// Initialises ODE once per process (idempotent) and silences its informational messages;
// numerical trouble is detected from the state instead.
void EnsureOdeInitialized();

class OdeScene {
 public:
  // With a space, the ground and every box live in an ODE hash space for dSpaceCollide; without,
  // they belong to no space and the caller pairs them up itself.
  explicit OdeScene(bool with_space);
  ~OdeScene();
  OdeScene(const OdeScene&) = delete;
  OdeScene& operator=(const OdeScene&) = delete;

  dWorldID world() const { return world_; }
  dSpaceID space() const { return space_; }  // Null without a space.
  dGeomID ground() const { return ground_; }
  dJointGroupID contacts() const { return contacts_; }

  // A box geom owned by the scene (in the space when there is one).
  dGeomID AddBox(double lx, double ly, double lz);

 private:
  dWorldID world_;
  dSpaceID space_;
  dGeomID ground_;
  dJointGroupID contacts_;
  std::vector<dGeomID> standalone_;  // Geoms in no space, destroyed by the scene.
};

}  // namespace ribo
