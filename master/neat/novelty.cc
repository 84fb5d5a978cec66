// Novelty: k-nearest-neighbour distances, the adaptive archive, rank blending.
#include "master/neat/novelty.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace ribo {
namespace {

double Distance(const Behaviour& a, const Behaviour& b) {
  double sum = 0.0;
  for (std::size_t d = 0; d < a.size(); ++d) sum += (a[d] - b[d]) * (a[d] - b[d]);
  return std::sqrt(sum);
}

}  // namespace

std::vector<double> Novelty(const std::vector<Behaviour>& population,
                            const std::vector<Behaviour>& archive, std::uint32_t neighbours) {
  std::vector<double> novelty(population.size(), 0.0);
  std::vector<double> distances;
  for (std::size_t i = 0; i < population.size(); ++i) {
    distances.clear();
    for (std::size_t j = 0; j < population.size(); ++j) {
      if (j != i) distances.push_back(Distance(population[i], population[j]));
    }
    for (const Behaviour& other : archive) distances.push_back(Distance(population[i], other));
    if (distances.empty()) continue;
    const std::size_t k = std::min<std::size_t>(neighbours, distances.size());
    // Sorted, so that the sum's order does not depend on how the nearest were found.
    std::partial_sort(distances.begin(), distances.begin() + static_cast<std::ptrdiff_t>(k),
                      distances.end());
    const double sum =
        std::accumulate(distances.begin(), distances.begin() + static_cast<std::ptrdiff_t>(k), 0.0);
    novelty[i] = sum / static_cast<double>(k);
  }
  return novelty;
}

double GrowArchive(const std::vector<Behaviour>& population, const std::vector<double>& novelty,
                   double threshold, const NoveltyConfig& config, std::vector<Behaviour>& archive,
                   std::uint32_t& added) {
  added = 0;
  for (std::size_t i = 0; i < population.size(); ++i) {
    if (novelty[i] > threshold) {
      archive.push_back(population[i]);
      ++added;
    }
  }
  if (added > config.max_additions) return threshold * config.threshold_raise;
  if (added == 0) return threshold * config.threshold_fall;
  return threshold;
}

std::vector<double> ScaledRanks(const std::vector<double>& values) {
  const std::size_t n = values.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(n, 0.5);
  if (n < 2) return ranks;
  for (std::size_t first = 0; first < n;) {
    std::size_t last = first;
    while (last + 1 < n && values[order[last + 1]] == values[order[first]]) ++last;
    const double mean_rank = static_cast<double>(first + last) / 2.0;
    for (std::size_t p = first; p <= last; ++p)
      ranks[order[p]] = mean_rank / static_cast<double>(n - 1);
    first = last + 1;
  }
  return ranks;
}

std::vector<double> NoveltyScores(const std::vector<double>& novelty,
                                  const std::vector<double>& objective, double fitness_weight) {
  if (fitness_weight == 0.0) return novelty;
  const std::vector<double> novelty_rank = ScaledRanks(novelty);
  const std::vector<double> objective_rank = ScaledRanks(objective);
  std::vector<double> scores(novelty.size());
  for (std::size_t i = 0; i < scores.size(); ++i) {
    scores[i] = (1.0 - fitness_weight) * novelty_rank[i] + fitness_weight * objective_rank[i];
  }
  return scores;
}

}  // namespace ribo
