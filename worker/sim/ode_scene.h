// OdeScene: the ODE objects of one simulation (world, optional collision space, ground, contact
// group, geoms), created together and destroyed together.
#pragma once

#include <ode/ode.h>

#include <stdexcept>
#include <vector>

namespace ribo {

// ODE's own error or failed internal check (for instance a quaternion that cannot be normalised
// once the numbers have overflowed). ODE would abort the process; the handlers that
// EnsureOdeInitialized installs throw this instead, from inside the ODE call. The step memory
// ODE then never gets back is freed with the last scene; 80 bytes of its threading bookkeeping
// stay lost per failure, so it is for the rare numbers that break ODE, not a way of running.
class OdeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Initialises ODE once per process (idempotent), silences its informational messages (numerical
// trouble is detected from the state instead) and turns its errors into OdeError.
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
  // A heightfield geom over `data`, owned by the scene with its data (freed after the geom).
  dGeomID AddHeightfield(dHeightfieldDataID data);

 private:
  dWorldID world_;
  dSpaceID space_;
  dGeomID ground_;
  dJointGroupID contacts_;
  std::vector<dGeomID> standalone_;  // Geoms in no space, destroyed by the scene.
  std::vector<dHeightfieldDataID> heightfields_;
};

}  // namespace ribo
