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
  if (a.size() < 2 || b.size() < 2) return std::nullopt;
  const auto na = static_cast<double>(a.size());
  const auto nb = static_cast<double>(b.size());
  const double ma = Mean(a);
  const double mb = Mean(b);
  const double va = Variance(a, ma) / na;
  const double vb = Variance(b, mb) / nb;
  const double df = (va + vb) * (va + vb) / (va * va / (na - 1) + vb * vb / (nb - 1));
  return MakeTest(ma - mb, std::sqrt(va + vb), df);
}

}  // namespace ribo
