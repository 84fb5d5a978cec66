// Sample summaries, t-tests, and the incomplete beta function behind their p-values.
#include "master/report/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace ribo {
namespace {

// Continued fraction for I_x(a, b), evaluated by the modified Lentz method; converges quickly
// for x < (a + 1) / (a + b + 2), and the symmetry I_x(a, b) = 1 - I_{1-x}(b, a) covers the rest.
double BetaContinuedFraction(double x, double a, double b) {
  constexpr double kTiny = 1e-300;
  constexpr double kEpsilon = 1e-15;
  const double qab = a + b;
  const double qap = a + 1.0;
  const double qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 1000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double step = d * c;
    h *= step;
    if (std::fabs(step - 1.0) < kEpsilon) break;
  }
  return h;
}

double Variance(const std::vector<double>& v, double mean) {
  double sum = 0.0;
  for (double x : v) sum += (x - mean) * (x - mean);
  return sum / static_cast<double>(v.size() - 1);
}

double Mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// The difference of means a - b with Welch's standard error and degrees of freedom.
struct WelchParts {
  double difference = 0.0;
  double standard_error = 0.0;
  double df = 0.0;
};
std::optional<WelchParts> Welch(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() < 2 || b.size() < 2) return std::nullopt;
  const auto na = static_cast<double>(a.size());
  const auto nb = static_cast<double>(b.size());
  const double ma = Mean(a);
  const double mb = Mean(b);
  const double va = Variance(a, ma) / na;
  const double vb = Variance(b, mb) / nb;
  return WelchParts{ma - mb, std::sqrt(va + vb),
                    (va + vb) * (va + vb) / (va * va / (na - 1) + vb * vb / (nb - 1))};
}

std::optional<TTest> MakeTest(double difference, double standard_error, double df) {
  if (!(standard_error > 0.0) || !(df > 0.0)) return std::nullopt;
  const double t = difference / standard_error;
  return TTest{t, df, TwoSidedTPValue(t, df)};
}

}  // namespace

SampleSummary Summarize(const std::vector<double>& sample) {
  SampleSummary s;
  s.n = sample.size();
  if (sample.empty()) return s;
  s.mean = Mean(sample);
  s.sd = sample.size() > 1 ? std::sqrt(Variance(sample, s.mean)) : 0.0;
  const auto [lo, hi] = std::minmax_element(sample.begin(), sample.end());
  s.min = *lo;
  s.max = *hi;
  return s;
}

double RegularizedIncompleteBeta(double x, double a, double b) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaContinuedFraction(x, a, b) / a;
  return 1.0 - front * BetaContinuedFraction(1.0 - x, b, a) / b;
}

double TwoSidedTPValue(double t, double df) {
  if (std::isinf(t)) return 0.0;
  return RegularizedIncompleteBeta(df / (df + t * t), df / 2.0, 0.5);
}

double UpperTPValue(double t, double df) {
  const double two_sided = TwoSidedTPValue(t, df);
  return t >= 0.0 ? two_sided / 2.0 : 1.0 - two_sided / 2.0;
}

double BinomialUpperTail(std::uint32_t k, std::uint32_t n, double p) {
  if (k == 0) return 1.0;
  if (k > n) return 0.0;
  // P(X >= k) = I_p(k, n - k + 1).
  return RegularizedIncompleteBeta(p, k, static_cast<double>(n - k) + 1.0);
}

std::optional<TTest> OneSampleTTest(const std::vector<double>& sample, double mu) {
  if (sample.size() < 2) return std::nullopt;
  const auto n = static_cast<double>(sample.size());
  const double mean = Mean(sample);
  return MakeTest(mean - mu, std::sqrt(Variance(sample, mean) / n), n - 1);
}

std::optional<TTest> StudentTTest(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() < 2 || b.size() < 2) return std::nullopt;
  const auto na = static_cast<double>(a.size());
  const auto nb = static_cast<double>(b.size());
  const double ma = Mean(a);
  const double mb = Mean(b);
  const double pooled = ((na - 1) * Variance(a, ma) + (nb - 1) * Variance(b, mb)) / (na + nb - 2);
  return MakeTest(ma - mb, std::sqrt(pooled * (1 / na + 1 / nb)), na + nb - 2);
}

std::optional<TTest> WelchTTest(const std::vector<double>& a, const std::vector<double>& b) {
  const std::optional<WelchParts> w = Welch(a, b);
  if (!w) return std::nullopt;
  return MakeTest(w->difference, w->standard_error, w->df);
}

}  // namespace ribo

namespace ribo {
namespace {

// Ranks of a's and b's values pooled (1-based, midranks for ties), a's first; and the sum over
// groups of tied values of t^3 - t, for the normal approximation's tie correction.
struct PooledRanks {
  std::vector<double> ranks;
  double tie_term = 0.0;
  bool ties = false;
};

PooledRanks RankPooled(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<std::pair<double, std::size_t>> values;
  values.reserve(a.size() + b.size());
  for (std::size_t i = 0; i < a.size(); ++i) values.emplace_back(a[i], i);
  for (std::size_t i = 0; i < b.size(); ++i) values.emplace_back(b[i], a.size() + i);
  std::sort(values.begin(), values.end());
  PooledRanks out;
  out.ranks.resize(values.size());
  for (std::size_t i = 0; i < values.size();) {
    std::size_t j = i;
    while (j + 1 < values.size() && values[j + 1].first == values[i].first) ++j;
    const double midrank = (static_cast<double>(i) + static_cast<double>(j)) / 2.0 + 1.0;
    for (std::size_t k = i; k <= j; ++k) out.ranks[values[k].second] = midrank;
    const auto t = static_cast<double>(j - i + 1);
    if (t > 1) {
      out.ties = true;
      out.tie_term += t * t * t - t;
    }
    i = j + 1;
  }
  return out;
}

// P(U >= u) for the U statistic of samples of m and n values without ties: the count of
// arrangements with each U, by the recursion f(u; m, n) = f(u - n; m - 1, n) + f(u; m, n - 1).
double ExactUpperTail(double u, std::size_t m, std::size_t n) {
  // counts[j][v]: arrangements of j values of the first sample among the first i of the second
  // with U = v, built up over i.
  const std::size_t top = m * n;
  std::vector<std::vector<double>> counts(m + 1, std::vector<double>(top + 1, 0.0));
  for (std::size_t j = 0; j <= m; ++j) counts[j][0] = 1.0;  // i = 0: U is 0.
  for (std::size_t i = 1; i <= n; ++i) {
    // f(v; j, i) = f(v - i; j - 1, i) + f(v; j, i - 1); j rising uses row j - 1 at this i.
    for (std::size_t j = 1; j <= m; ++j) {
      std::vector<double> next(top + 1, 0.0);
      for (std::size_t v = 0; v <= top; ++v) {
        next[v] = counts[j][v] + (v >= i ? counts[j - 1][v - i] : 0.0);
      }
      counts[j] = std::move(next);
    }
  }
  const std::vector<double>& f = counts[m];
  double total = 0.0;
  double upper = 0.0;
  for (std::size_t v = 0; v <= top; ++v) {
    total += f[v];
    if (static_cast<double>(v) >= u) upper += f[v];
  }
  return upper / total;
}

}  // namespace

double UpperTQuantile(double upper, double df) {
  // UpperTPValue falls as t rises: bracket, then bisect to the last bit.
  double lo = -1.0;
  double hi = 1.0;
  while (UpperTPValue(hi, df) > upper) hi *= 2.0;
  while (UpperTPValue(lo, df) < upper) lo *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * std::max(1.0, std::fabs(hi)); ++i) {
    const double mid = (lo + hi) / 2.0;
    (UpperTPValue(mid, df) > upper ? lo : hi) = mid;
  }
  return (lo + hi) / 2.0;
}

std::optional<MeanDifference> WelchInterval(const std::vector<double>& a,
                                            const std::vector<double>& b, double confidence) {
  const std::optional<WelchParts> w = Welch(a, b);
  if (!w || !(w->standard_error > 0.0)) return std::nullopt;
  MeanDifference d;
  d.difference = w->difference;
  d.standard_error = w->standard_error;
  d.df = w->df;
  const double t = UpperTQuantile((1.0 - confidence) / 2.0, d.df);
  d.low = d.difference - t * d.standard_error;
  d.high = d.difference + t * d.standard_error;
  return d;
}

std::optional<double> MeanHalfWidth(std::size_t n, double sd, double confidence) {
  if (n < 2) return std::nullopt;
  const auto df = static_cast<double>(n - 1);
  return UpperTQuantile((1.0 - confidence) / 2.0, df) * sd / std::sqrt(static_cast<double>(n));
}

std::optional<Equivalence> WelchEquivalence(const std::vector<double>& a,
                                            const std::vector<double>& b, double margin) {
  const std::optional<MeanDifference> d = WelchInterval(a, b);
  if (!d || !(margin > 0.0)) return std::nullopt;
  Equivalence e;
  e.p_lower = UpperTPValue((d->difference + margin) / d->standard_error, d->df);
  e.p_upper = UpperTPValue((margin - d->difference) / d->standard_error, d->df);
  e.p = std::max(e.p_lower, e.p_upper);
  return e;
}

std::optional<RankTest> MannWhitneyU(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty() || b.empty()) return std::nullopt;
  const PooledRanks pooled = RankPooled(a, b);
  const auto n1 = static_cast<double>(a.size());
  const auto n2 = static_cast<double>(b.size());
  double rank_sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) rank_sum += pooled.ranks[i];
  RankTest test;
  test.u = rank_sum - n1 * (n1 + 1.0) / 2.0;
  const double larger = std::max(test.u, n1 * n2 - test.u);
  test.exact = (a.size() <= 8 || b.size() <= 8) && !pooled.ties;
  if (test.exact) {
    test.p = std::min(1.0, 2.0 * ExactUpperTail(larger, a.size(), b.size()));
    return test;
  }
  const double n = n1 + n2;
  const double s = std::sqrt(n1 * n2 / 12.0 * ((n + 1.0) - pooled.tie_term / (n * (n - 1.0))));
  const double z = (larger - n1 * n2 / 2.0 - 0.5) / s;  // Continuity-corrected.
  // Every value tied: no spread to rank, and SciPy's p of 1.
  test.p = s > 0.0 ? std::min(1.0, std::erfc(z / std::sqrt(2.0))) : 1.0;
  return test;
}

std::optional<double> VarghaDelaneyA12(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty() || b.empty()) return std::nullopt;
  double wins = 0.0;
  for (const double x : a) {
    for (const double y : b) wins += x > y ? 1.0 : (x == y ? 0.5 : 0.0);
  }
  return wins / (static_cast<double>(a.size()) * static_cast<double>(b.size()));
}

std::vector<double> HolmAdjusted(const std::vector<double>& p) {
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t i, std::size_t j) { return p[i] < p[j]; });
  std::vector<double> adjusted(p.size());
  double running = 0.0;
  const auto m = static_cast<double>(p.size());
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    running = std::max(running, std::min(1.0, (m - static_cast<double>(rank)) * p[order[rank]]));
    adjusted[order[rank]] = running;
  }
  return adjusted;
}

}  // namespace ribo
