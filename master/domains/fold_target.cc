// Fold-pattern matching.
#include "master/domains/fold_target.h"

#include "common/cppn/network.h"
#include "common/ribbon/decode.h"
#include "common/ribbon/seed_genome.h"

namespace ribo {

Genome FoldTargetReferenceGenome() {
  Genome genome = RibbonSeedGenome(false, 0.0);
  constexpr std::uint32_t kHidden = 6;
  genome.nodes.push_back({kHidden, NodeKind::kHidden, Activation::kSin});
  // The seed's links: d -> ud, bias -> ud, d -> lr, bias -> lr (innovations 0..3).
  genome.connections[0].weight = 0.0;
  genome.connections[1].weight = 0.0;
  genome.connections[2].weight = -2.0;  // Left (lr > 0.4) near the centre.
  genome.connections[3].weight = 0.5;
  genome.connections.push_back({4, kNodeX, kHidden, 4.0, true});
  genome.connections.push_back({5, kHidden, kNodeUpDown, 1.0, true});
  return genome;
}

FoldTarget DefaultFoldTarget() {
  FoldTarget target;
  target.layout.segments = 60;
  target.layout.motor_spacing = 30;
  Network network = Network::Compile(FoldTargetReferenceGenome()).value();
  target.pattern = DecodeRibbon(network, target.layout, target.fold_threshold);
  return target;
}

Result<Score> ScoreFoldTarget(const Genome& genome, const FoldTarget& target) {
  Result<Network> network = Network::Compile(genome);
  if (!network) return network.failure();
  if (Status problem = CheckRibbonNetwork(*network, target.layout, Controller::kAntiphase);
      !problem)
    return problem.failure();
  const FoldPattern pattern = DecodeRibbon(network.value(), target.layout, target.fold_threshold);
  std::uint32_t positions = 0;
  std::uint32_t matched = 0;
  for (std::uint32_t p = 1; p < pattern.size(); ++p) {
    if (p % target.layout.motor_spacing == 0) continue;
    ++positions;
    if (pattern[p] == target.pattern[p]) ++matched;
  }
  const double share = static_cast<double>(matched) / positions;
  return Score{share, matched == positions};
}

Problem FoldTargetProblem(const FoldTarget& target) {
  return {RibbonSeedGenome(false, 0.0),
          [target](const Genome& genome) { return ScoreFoldTarget(genome, target); }};
}

}  // namespace ribo
