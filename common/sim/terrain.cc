// Terrain heights and the tasks' fitness.
#include "common/sim/terrain.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/util/rng.h"

namespace ribo {

Status ValidateTerrain(const TerrainConfig& c) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (c.kind == TerrainKind::kRough) {
    if (!positive(c.rough_cell_m)) return Error{"rough_cell_m must be > 0"};
    if (!(std::isfinite(c.rough_amplitude_m) && c.rough_amplitude_m >= 0))
      return Error{"rough_amplitude_m must be >= 0"};
    if (!positive(c.rough_size_m)) return Error{"rough_size_m must be > 0"};
    if (c.rough_size_m / c.rough_cell_m + 1 > kMaxHeightfieldSamples) {
      return Error{"rough_size_m / rough_cell_m must be at most " +
                   std::to_string(kMaxHeightfieldSamples - 1) + " cells a side"};
    }
  }
  if (c.kind == TerrainKind::kSteps) {
    if (!(std::isfinite(c.step_rise_m) && c.step_rise_m >= 0))
      return Error{"step_rise_m must be >= 0"};
    if (!positive(c.step_tread_m)) return Error{"step_tread_m must be > 0"};
    if (c.step_count == 0 || c.step_count > kMaxStairSteps)
      return Error{"step_count must be in [1, " + std::to_string(kMaxStairSteps) + "]"};
  }
  return Status::Ok();
}

Terrain::Terrain(const TerrainConfig& config) : config_(config) {
  if (config.kind == TerrainKind::kRough) {
    samples_ =
        static_cast<std::uint32_t>(std::floor(config.rough_size_m / config.rough_cell_m)) + 1;
    heights_.resize(std::size_t{samples_} * samples_);
    Rng rng(config.rough_seed);
    for (double& h : heights_) h = rng.Uniform(0.0, config.rough_amplitude_m);
  }
  if (config.kind == TerrainKind::kSteps) {
    // The last step runs on far beyond any walk (the instability limit stops runaways first).
    constexpr double kEndOfTheWorld = 1e4;
    for (std::uint32_t k = 1; k <= config.step_count; ++k) {
      const double begin = k * config.step_tread_m;
      const double end =
          k == config.step_count ? begin + kEndOfTheWorld : begin + config.step_tread_m;
      steps_.push_back({begin, end, k * config.step_rise_m});
    }
  }
}

double Terrain::MaxHeightIn(double x0, double x1, double y0, double y1) const {
  switch (config_.kind) {
    case TerrainKind::kFlat:
      return 0.0;
    case TerrainKind::kRough: {
      // The heightfield's triangles lie below their corner samples: the samples of every cell
      // the rectangle touches bound it.
      const double cell = config_.rough_cell_m;
      const double half = (samples_ - 1) * cell / 2.0;
      const auto last = static_cast<double>(samples_ - 1);
      const auto index = [&](double v, bool up) {
        const double i = (v + half) / cell;
        return static_cast<std::uint32_t>(std::clamp(up ? std::ceil(i) : std::floor(i), 0.0, last));
      };
      if (x1 < -half || x0 > half || y1 < -half || y0 > half) return 0.0;
      double top = 0.0;
      for (std::uint32_t j = index(y0, false); j <= index(y1, true); ++j) {
        for (std::uint32_t i = index(x0, false); i <= index(x1, true); ++i)
          top = std::max(top, heights_[std::size_t{j} * samples_ + i]);
      }
      return top;
    }
    case TerrainKind::kSteps: {
      double top = 0.0;
      for (const StepBox& step : steps_) {
        if (step.x_begin <= x1 && x0 <= step.x_end) top = std::max(top, step.top);
      }
      return top;
    }
  }
  return 0.0;
}

double TaskFitness(Task task, const Eigen::Vector3d& start, const Eigen::Vector3d& end) {
  const double climb = std::fabs(start.z() - end.z());
  if (task == Task::kDirected) return (end.x() - start.x()) - climb;
  return std::hypot(start.x() - end.x(), start.y() - end.y()) - climb;
}

}  // namespace ribo
