// Terrain geoms.
#include "worker/sim/ode_terrain.h"

#include <cmath>

namespace ribo {
namespace {

// As the ground's cull (broad_phase.cc): rounding of a bound must not drop a contact.
constexpr double kMargin = 1e-6;

}  // namespace

OdeTerrain::OdeTerrain(OdeScene& scene, const Terrain& terrain) : terrain_(terrain) {
  const TerrainConfig& c = terrain.config();
  if (c.kind == TerrainKind::kRough) {
    const int n = static_cast<int>(terrain.samples_per_side());
    const double side = (n - 1) * c.rough_cell_m;
    // ODE's heightfield lies in its local x-z plane with y up; row r of its samples is at local
    // z = -side/2 + r * cell. The geom is turned so local y is world z and local z is world -y,
    // so row r holds the terrain's row n - 1 - r.
    std::vector<double> rows(terrain.heights().size());
    const auto samples = static_cast<std::size_t>(n);
    for (std::size_t r = 0; r < samples; ++r) {
      for (std::size_t i = 0; i < samples; ++i)
        rows[r * samples + i] = terrain.heights()[(samples - 1 - r) * samples + i];
    }
    const dHeightfieldDataID data = dGeomHeightfieldDataCreate();
    dGeomHeightfieldDataBuildDouble(data, rows.data(), /*bCopyHeightData=*/1, side, side, n, n,
                                    /*scale=*/1.0, /*offset=*/0.0, /*thickness=*/1.0,
                                    /*bWrap=*/0);
    dGeomHeightfieldDataSetBounds(data, 0.0, c.rough_amplitude_m);
    const dGeomID field = scene.AddHeightfield(data);
    dMatrix3 turn;
    dRFromAxisAndAngle(turn, 1, 0, 0, M_PI / 2);  // Local y -> world z, local z -> world -y.
    dGeomSetRotation(field, turn);
    dGeomSetPosition(field, 0, 0, 0);
    geoms_.push_back(field);
  }
  if (c.kind == TerrainKind::kSteps) {
    for (const StepBox& step : terrain.steps()) {
      const double length = step.x_end - step.x_begin;
      // A solid block from below the plane to the step's top, wide as the world.
      constexpr double kWidth = 2e4;
      constexpr double kBelow = 1.0;
      const dGeomID box = scene.AddBox(length, kWidth, step.top + kBelow);
      dGeomSetPosition(box, (step.x_begin + step.x_end) / 2, 0, (step.top - kBelow) / 2);
      geoms_.push_back(box);
    }
  }
}

void OdeTerrain::Near(const std::array<double, 6>& b, std::vector<dGeomID>* out) const {
  const TerrainConfig& c = terrain_.config();
  if (c.kind == TerrainKind::kRough) {
    if (b[4] <= terrain_.MaxHeightIn(b[0], b[1], b[2], b[3]) + kMargin) out->push_back(geoms_[0]);
    return;
  }
  if (c.kind == TerrainKind::kSteps) {
    for (std::size_t k = 0; k < geoms_.size(); ++k) {
      const StepBox& step = terrain_.steps()[k];
      if (step.x_begin <= b[1] + kMargin && b[0] <= step.x_end + kMargin &&
          b[4] <= step.top + kMargin)
        out->push_back(geoms_[k]);
    }
  }
}

}  // namespace ribo
