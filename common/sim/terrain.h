// The ground the robot walks on and what it is scored for (docs/model.md "Terrain and task"):
// the paper's flat plane, or one of the harder environments its future work asks for (section
// 6), built the same for every robot of a treatment. Pure geometry: heights, never ODE.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "common/util/result.h"

namespace ribo {

enum class TerrainKind : std::uint8_t {
  kFlat,   // The plane z = 0 (the paper).
  kRough,  // A heightfield of random heights in [0, amplitude] on a square grid, from a seed.
  kSteps,  // A staircase rising along +x: the first riser one tread ahead of the origin.
};

enum class Task : std::uint8_t {
  kDistance,  // Eq. (1): horizontal distance travelled minus the change in height.
  kDirected,  // Displacement along +x minus the change in height: turning and falling don't pay.
};

struct TerrainConfig {
  TerrainKind kind = TerrainKind::kFlat;
  double rough_cell_m = 0.5;       // Grid spacing of the heightfield.
  double rough_amplitude_m = 0.1;  // Heights are uniform in [0, this].
  // Side of the square heightfield, centred on the origin, rounded down to whole cells; beyond
  // it lies the plane z = 0.
  double rough_size_m = 60.0;
  std::uint64_t rough_seed = 1;  // Same seed, same heights, for every robot.
  double step_rise_m = 0.05;
  double step_tread_m = 1.0;
  std::uint32_t step_count = 20;  // The last step's top goes on to the end of the world.

  bool operator==(const TerrainConfig&) const = default;
};

// Input-sanity limits (a terrain comes from the network): far above any experiment.
inline constexpr std::uint32_t kMaxHeightfieldSamples = 1000;  // Per side.
inline constexpr std::uint32_t kMaxStairSteps = 1000;

Status ValidateTerrain(const TerrainConfig& config);

// A step of the staircase as a solid box from z = 0 to its top.
struct StepBox {
  double x_begin = 0.0;
  double x_end = 0.0;
  double top = 0.0;
};

// The terrain, built once per evaluation from its configuration.
class Terrain {
 public:
  // REQUIRES: ValidateTerrain(config) passes.
  explicit Terrain(const TerrainConfig& config);

  const TerrainConfig& config() const { return config_; }

  // The highest point of the terrain over the rectangle [x0, x1] x [y0, y1] (0 where it is the
  // plane): for lifting the robot clear of it and for culling contacts. Never below the surface
  // anywhere in the rectangle.
  double MaxHeightIn(double x0, double x1, double y0, double y1) const;

  // ROUGH: samples per side and their heights, row by row along y, each row along x; sample
  // (i, j) sits at (-h + i * cell, -h + j * cell), h = (samples - 1) * cell / 2.
  std::uint32_t samples_per_side() const { return samples_; }
  const std::vector<double>& heights() const { return heights_; }
  // STEPS: the steps in order along +x.
  const std::vector<StepBox>& steps() const { return steps_; }

 private:
  TerrainConfig config_;
  std::uint32_t samples_ = 0;
  std::vector<double> heights_;
  std::vector<StepBox> steps_;
};

// The fitness of a walk from `start` to `end` (centres of mass) for the task.
double TaskFitness(Task task, const Eigen::Vector3d& start, const Eigen::Vector3d& end);

}  // namespace ribo
