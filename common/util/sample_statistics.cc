#include "common/util/sample_statistics.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>

namespace ribo {
namespace {

// Ranks 0..n-1; equal values keep their order (stable), so the result is deterministic.
std::vector<double> Ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&v](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  for (std::size_t i = 0; i < order.size(); ++i) rank[order[i]] = static_cast<double>(i);
  return rank;
}

}  // namespace

double Mean(const std::vector<double>& v) {
  assert(!v.empty());
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double Median(std::vector<double> v) {
  assert(!v.empty());
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

double Quantile(std::vector<double> v, double q) {
  assert(!v.empty() && q >= 0 && q <= 1);
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

double Spearman(const std::vector<double>& a, const std::vector<double>& b) {
  assert(a.size() == b.size() && a.size() >= 2);
  const std::vector<double> ra = Ranks(a);
  const std::vector<double> rb = Ranks(b);
  // Both rank lists are permutations of 0..n-1, so they share mean and variance.
  const double mean = (static_cast<double>(a.size()) - 1) / 2;
  double num = 0;
  double den = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num += (ra[i] - mean) * (rb[i] - mean);
    den += (ra[i] - mean) * (ra[i] - mean);
  }
  return num / den;
}

double MedianAbsDifference(const std::vector<double>& a, const std::vector<double>& b) {
  assert(a.size() == b.size());
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = std::fabs(a[i] - b[i]);
  return Median(d);
}

}  // namespace ribo
