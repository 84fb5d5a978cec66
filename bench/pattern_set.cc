#include "bench/pattern_set.h"

#include <cstdio>

namespace ribo {

void AddPatternSetOptions(CLI::App& app, PatternSet& set, const std::string& patterns_help) {
  app.add_option("--patterns", set.patterns, patterns_help)->capture_default_str();
  app.add_option("--fold-chance", set.fold_chance, "Chance of a fold at each allowed position")
      ->capture_default_str();
  app.add_option("--seed", set.seed, "Seed of the random patterns")->capture_default_str();
  app.add_option("--config", set.layouts, "SEGMENTSxSPACING, repeatable")->capture_default_str();
}

void AddEngineOption(CLI::App& app, std::string& engine, const std::string& help) {
  app.add_option("--engine", engine, help)
      ->check(CLI::IsMember({"fast", "reference"}))
      ->capture_default_str();
}

SimulationEngine EngineNamed(const std::string& engine) {
  return engine == "reference" ? SimulationEngine::kReference : SimulationEngine::kFast;
}

Result<std::vector<BenchLayout>> ParseLayouts(const std::vector<std::string>& layouts) {
  std::vector<BenchLayout> parsed;
  for (const std::string& name : layouts) {
    unsigned segments = 0;
    unsigned spacing = 0;
    char rest = 0;
    if (std::sscanf(name.c_str(), "%ux%u%c", &segments, &spacing, &rest) != 2 || spacing == 0 ||
        segments == 0 || segments % spacing != 0) {
      return Error{"--config " + name + ": expected SEGMENTSxSPACING, e.g. 60x30"};
    }
    parsed.push_back({name, segments, spacing});
  }
  return parsed;
}

}  // namespace ribo
