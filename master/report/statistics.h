// Statistics of a sweep's results: summaries of samples and two-sample t-tests (Student's with
// pooled variance, and Welch's), with two-sided p-values from the t distribution. Pure math.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

namespace ribo {

struct SampleSummary {
  std::size_t n = 0;
  double mean = 0.0;
  double sd = 0.0;  // Sample standard deviation (n - 1); 0 for n < 2.
  double min = 0.0;
  double max = 0.0;
};

SampleSummary Summarize(const std::vector<double>& sample);

struct TTest {
  double t = 0.0;
  double df = 0.0;
  double p = 1.0;  // Two-sided.
};

// Each needs at least two values per sample; nullopt otherwise, or when both samples have no
// spread (the statistic is undefined).
std::optional<TTest> StudentTTest(const std::vector<double>& a, const std::vector<double>& b);
std::optional<TTest> WelchTTest(const std::vector<double>& a, const std::vector<double>& b);

// One-sample t-test of the mean against `mu`; nullopt for fewer than two values or no spread.
std::optional<TTest> OneSampleTTest(const std::vector<double>& sample, double mu);

// P(|T| >= |t|) for Student's t distribution with df degrees of freedom (df > 0).
double TwoSidedTPValue(double t, double df);
// P(T >= t), one-sided.
double UpperTPValue(double t, double df);

// P(X >= k) for X binomial with n trials of probability p (k <= n, p in [0, 1]).
double BinomialUpperTail(std::uint32_t k, std::uint32_t n, double p);

// The regularized incomplete beta function I_x(a, b), for a, b > 0 and x in [0, 1].
double RegularizedIncompleteBeta(double x, double a, double b);

}  // namespace ribo
