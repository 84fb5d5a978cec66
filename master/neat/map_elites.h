// MAP-Elites' grid (Mouret and Clune 2015; docs/model.md "Search beyond the paper"): which cell
// a design's two descriptors fall in, who holds each cell, and what the grid amounts to. Pure.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "master/neat/neat_config.h"
#include "master/neat/run_state.h"

namespace ribo {

// The cell of `niche`: height bin * fold_bins + fold bin, each descriptor split evenly from 0
// to its top (max_height_ratio, 1), values beyond the top in the last bin and below 0 (or NaN)
// in the first.
std::uint32_t CellOf(const std::array<double, 2>& niche, const MapElitesConfig& config);

// Puts `candidate` in its cell (candidate.cell) when the cell is empty or its objective is higher
// than the occupant's; the occupant keeps a tie. `elites` stays in cell order. True if placed.
bool PlaceElite(std::vector<Elite>& elites, Elite candidate);

// The share of the grid's cells that hold an elite.
double Coverage(const std::vector<Elite>& elites, const MapElitesConfig& config);

// The sum of the elites' fitness, in cell order.
double QdScore(const std::vector<Elite>& elites);

}  // namespace ribo
