// ribo-bench-eval: milliseconds per evaluation of random legal fold patterns, and where the time
// goes (fold check, building the ODE scene, collision detection, stepping). Prints figures; it
// asserts nothing, so a busy machine cannot make it fail.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "common/ribbon/fold_collision.h"
#include "common/ribbon/geometry.h"
#include "common/util/rng.h"
#include "worker/sim/evaluate.h"

namespace ribo {
namespace {

using Clock = std::chrono::steady_clock;

// Accumulates the time spent in each simulation phase.
class PhaseTimer : public PhaseObserver {
 public:
  void Enter(SimulationPhase phase) override {
    const Clock::time_point now = Clock::now();
    if (has_current_)
      seconds_[static_cast<int>(current_)] += std::chrono::duration<double>(now - since_).count();
    current_ = phase;
    since_ = now;
    has_current_ = phase != SimulationPhase::kDone;
  }
  double seconds(SimulationPhase phase) const { return seconds_[static_cast<int>(phase)]; }

 private:
  double seconds_[4] = {0, 0, 0, 0};
  SimulationPhase current_ = SimulationPhase::kBuild;
  Clock::time_point since_;
  bool has_current_ = false;
};

// A pattern folding at each allowed position with probability `fold_chance`.
FoldPattern RandomPattern(Rng& rng, std::uint32_t segments, std::uint32_t spacing,
                          double fold_chance) {
  FoldPattern pattern(segments, Fold::kNone);
  for (std::uint32_t p = 1; p < segments; ++p) {
    if (p % spacing != 0 && rng.Chance(fold_chance))
      pattern[p] = static_cast<Fold>(1 + rng.Below(4));
  }
  return pattern;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

double Seconds(Clock::time_point from) {
  return std::chrono::duration<double>(Clock::now() - from).count();
}

void Bench(std::uint32_t segments, std::uint32_t spacing, int wanted, double fold_chance,
           std::uint64_t seed) {
  Rng rng(seed);
  const FoldingConfig folding;
  EvaluationRequest request;
  request.layout.segments = segments;
  request.layout.motor_spacing = spacing;

  std::vector<double> pass_ms;
  std::vector<double> reject_ms;
  std::vector<double> check_us;
  double check_s = 0;
  double build_s = 0;
  double collide_s = 0;
  double step_s = 0;
  double total_s = 0;
  int attempts = 0;
  while (static_cast<int>(pass_ms.size()) < wanted && attempts < 100 * wanted) {
    ++attempts;
    request.robot = RandomPattern(rng, segments, spacing, fold_chance);
    // The fold check on its own, as the evaluation runs it first.
    const Clock::time_point check_start = Clock::now();
    const FoldedRibbon ribbon = FoldRibbon(std::get<FoldPattern>(request.robot), spacing, folding);
    const bool collides = FindFoldCollision(ribbon, folding.overlap_tolerance_m).has_value();
    const double check = Seconds(check_start);
    if (collides) {
      reject_ms.push_back(1e3 * check);
      continue;
    }
    PhaseTimer timer;
    const Clock::time_point start = Clock::now();
    const Evaluation e = Evaluate(request, &timer);
    const double seconds = Seconds(start);
    if (e.status != EvaluationStatus::kOk) continue;  // Unstable: not a passing evaluation.
    pass_ms.push_back(1e3 * seconds);
    check_us.push_back(1e6 * check);
    total_s += seconds;
    check_s += check;
    build_s += timer.seconds(SimulationPhase::kBuild);
    collide_s += timer.seconds(SimulationPhase::kCollide);
    step_s += timer.seconds(SimulationPhase::kStep);
  }
  if (pass_ms.empty()) {
    std::printf("%4u x%-2u  no legal pattern found in %d attempts\n", segments, spacing, attempts);
    return;
  }
  const double median = Median(pass_ms);
  std::printf(
      "%4u x%-2u %3u motors | passing: n=%3zu median %7.1f ms  %6.1f eval/s/core, fold check "
      "%6.1f us | fold check %4.1f%%  build %4.1f%%  collide %4.1f%%  step %4.1f%% | rejected: "
      "n=%3zu median %.3f ms\n",
      segments, spacing, MotorCount(segments, spacing), pass_ms.size(), median, 1e3 / median,
      Median(check_us), 100 * check_s / total_s, 100 * build_s / total_s, 100 * collide_s / total_s,
      100 * step_s / total_s, reject_ms.size(), reject_ms.empty() ? 0.0 : Median(reject_ms));
}

int Main(int argc, char** argv) {
  CLI::App app{"ribo-bench-eval: cost of one evaluation on random legal fold patterns"};
  int patterns = 15;
  double fold_chance = 0.1;
  std::uint64_t seed = 1;
  std::vector<std::string> configs = {"60x30", "150x10", "300x10"};
  app.add_option("--patterns", patterns, "Passing patterns per configuration")
      ->capture_default_str();
  app.add_option("--fold-chance", fold_chance, "Chance of a fold at each allowed position")
      ->capture_default_str();
  app.add_option("--seed", seed, "Seed of the random patterns")->capture_default_str();
  app.add_option("--config", configs, "SEGMENTSxSPACING, repeatable")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  for (const std::string& config : configs) {
    unsigned segments = 0;
    unsigned spacing = 0;
    if (std::sscanf(config.c_str(), "%ux%u", &segments, &spacing) != 2 || spacing == 0 ||
        segments % spacing != 0) {
      std::fprintf(stderr, "ribo-bench-eval: --config %s: expected SEGMENTSxSPACING, e.g. 60x30\n",
                   config.c_str());
      return 2;
    }
    Bench(segments, spacing, patterns, fold_chance, seed);
  }
  return 0;
}

}  // namespace
}  // namespace ribo

int main(int argc, char** argv) {
  try {
    return ribo::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ribo-bench-eval: %s\n", e.what());
    return 1;
  }
}
