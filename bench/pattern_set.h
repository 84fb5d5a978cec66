// The random legal fold patterns the evaluation benchmarks run, and the command-line options
// that choose them, shared by ribo-bench-eval and ribo-bench-agreement.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "common/sim/physics_config.h"
#include "common/util/result.h"

namespace ribo {

// One ribbon layout to run, named as on the command line ("60x30").
struct BenchLayout {
  std::string name;
  std::uint32_t segments = 0;
  std::uint32_t spacing = 0;
};

struct PatternSet {
  int patterns = 15;         // Per layout.
  double fold_chance = 0.1;  // Of a fold at each allowed position.
  std::uint64_t seed = 1;
  std::vector<std::string> layouts;  // SEGMENTSxSPACING.
};

// --patterns (described by `patterns_help`), --fold-chance, --seed and --config, with the
// values in `set` as defaults.
void AddPatternSetOptions(CLI::App& app, PatternSet& set, const std::string& patterns_help);

// --engine fast|reference into `engine` (the name; EngineNamed converts it).
void AddEngineOption(CLI::App& app, std::string& engine, const std::string& help);
SimulationEngine EngineNamed(const std::string& engine);

// The layouts, or an error naming the first that is not SEGMENTSxSPACING with a spacing that
// divides the length.
Result<std::vector<BenchLayout>> ParseLayouts(const std::vector<std::string>& layouts);

}  // namespace ribo
