// Gene alignment and inheritance in crossover.
#include "master/neat/crossover.h"

namespace ribo {

Genome Crossover(const Genome& fitter, const Genome& other, double reenable_probability, Rng& rng) {
  Genome child = fitter;
  auto theirs = other.connections.begin();
  for (ConnectionGene& gene : child.connections) {
    while (theirs != other.connections.end() && theirs->innovation < gene.innovation) ++theirs;
    const bool matching =
        theirs != other.connections.end() && theirs->innovation == gene.innovation;
    // Disjoint and excess genes are the fitter parent's as they are, but for re-enabling.
    bool disabled = !gene.enabled;
    if (matching) {
      if (rng.Chance(0.5)) gene.weight = theirs->weight;
      disabled = disabled || !theirs->enabled;
    }
    if (disabled) gene.enabled = rng.Chance(reenable_probability);
  }
  return child;
}

}  // namespace ribo
