// The terrain's geoms in an ODE scene (docs/model.md "Terrain and task"): none on flat ground
// (the scene's plane is the ground), a heightfield for ROUGH, one static box per step for STEPS.
// The plane stays under everything, beyond the heightfield and before the first step.
#pragma once

#include <ode/ode.h>

#include <array>
#include <vector>

#include "common/sim/terrain.h"
#include "worker/sim/ode_scene.h"

namespace ribo {

class OdeTerrain {
 public:
  OdeTerrain(OdeScene& scene, const Terrain& terrain);

  // Appends the terrain geoms a robot box with these bounds (ODE's AABB layout: min x, max x,
  // min y, max y, min z, max z) may touch: those whose top over its footprint reaches its bottom.
  void Near(const std::array<double, 6>& bounds, std::vector<dGeomID>* out) const;

  bool empty() const { return geoms_.empty(); }

 private:
  const Terrain& terrain_;
  std::vector<dGeomID> geoms_;  // The heightfield, or the steps in order.
};

}  // namespace ribo
