// MAP-Elites: cells, placement, coverage and QD-score.
#include "master/neat/map_elites.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace ribo {
namespace {

std::uint32_t BinOf(double value, double top, std::uint32_t bins) {
  const double scaled = value / top * static_cast<double>(bins);
  if (!(scaled > 0.0)) return 0;  // Below 0, and NaN.
  if (scaled >= static_cast<double>(bins)) return bins - 1;
  return static_cast<std::uint32_t>(scaled);
}

}  // namespace

std::uint32_t CellOf(const std::array<double, 2>& niche, const MapElitesConfig& config) {
  return BinOf(niche[0], config.max_height_ratio, config.height_bins) * config.fold_bins +
         BinOf(niche[1], 1.0, config.fold_bins);
}

bool PlaceElite(std::vector<Elite>& elites, Elite candidate) {
  const auto at =
      std::lower_bound(elites.begin(), elites.end(), candidate.cell,
                       [](const Elite& elite, std::uint32_t cell) { return elite.cell < cell; });
  if (at != elites.end() && at->cell == candidate.cell) {
    if (!(candidate.objective > at->objective)) return false;
    *at = std::move(candidate);
    return true;
  }
  elites.insert(at, std::move(candidate));
  return true;
}

double Coverage(const std::vector<Elite>& elites, const MapElitesConfig& config) {
  return static_cast<double>(elites.size()) / static_cast<double>(config.cells());
}

double QdScore(const std::vector<Elite>& elites) {
  double sum = 0.0;
  for (const Elite& elite : elites) sum += elite.fitness;
  return sum;
}

}  // namespace ribo
