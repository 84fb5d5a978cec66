// Statistics of a sweep's results: summaries of samples, two-sample t-tests (Student's with
// pooled variance, and Welch's) with two-sided p-values from the t distribution, the difference
// of means with its confidence interval, equivalence by two one-sided tests, the Mann-Whitney U
// test with the Vargha-Delaney A12, and Holm's adjustment of a family of p-values. Pure math,
// checked against SciPy by tests/master/report/statistics_reference_test.py.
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

// The difference of means a - b with Welch's standard error and degrees of freedom, and its
// two-sided confidence interval at `confidence`. Nothing for fewer than two values in a sample
// or no spread in either.
struct MeanDifference {
  double difference = 0.0;
  double standard_error = 0.0;
  double df = 0.0;
  double low = 0.0;
  double high = 0.0;
};
std::optional<MeanDifference> WelchInterval(const std::vector<double>& a,
                                            const std::vector<double>& b, double confidence = 0.95);

// The half-width of a mean's two-sided confidence interval at `confidence`, from a sample of n
// with standard deviation sd: t(n - 1) sd / sqrt(n). Nothing for n < 2.
std::optional<double> MeanHalfWidth(std::size_t n, double sd, double confidence = 0.95);

// Equivalence within +-margin (margin > 0) by two one-sided Welch tests (TOST): p_lower tests
// a - b > -margin, p_upper a - b < margin; p is the larger, and the difference lies within the
// margin at level alpha when p < alpha. Nothing where WelchInterval gives nothing.
struct Equivalence {
  double p = 1.0;
  double p_lower = 1.0;
  double p_upper = 1.0;
};
std::optional<Equivalence> WelchEquivalence(const std::vector<double>& a,
                                            const std::vector<double>& b, double margin);

// The Mann-Whitney U test of a against b, two-sided, as SciPy's mannwhitneyu with its defaults
// (method "auto", continuity correction): exact when a sample has at most 8 values and no value
// is tied, else the normal approximation with the tie correction. u is U of a (ranks of a,
// midranks for ties, minus n_a (n_a + 1) / 2). Nothing when a sample is empty.
struct RankTest {
  double u = 0.0;
  double p = 1.0;
  bool exact = false;
};
std::optional<RankTest> MannWhitneyU(const std::vector<double>& a, const std::vector<double>& b);

// Vargha and Delaney's A12: the chance that a value of a exceeds one of b, ties counting half
// (0.5: no effect). Nothing when a sample is empty.
std::optional<double> VarghaDelaneyA12(const std::vector<double>& a, const std::vector<double>& b);

// Holm's step-down adjustment of a family of p-values, in the given order.
std::vector<double> HolmAdjusted(const std::vector<double>& p);

// The t value with P(T >= t) = upper for df degrees of freedom (upper in (0, 1), df > 0).
double UpperTQuantile(double upper, double df);

// P(|T| >= |t|) for Student's t distribution with df degrees of freedom (df > 0).
double TwoSidedTPValue(double t, double df);
// P(T >= t), one-sided.
double UpperTPValue(double t, double df);

// P(X >= k) for X binomial with n trials of probability p (k <= n, p in [0, 1]).
double BinomialUpperTail(std::uint32_t k, std::uint32_t n, double p);

// The regularized incomplete beta function I_x(a, b), for a, b > 0 and x in [0, 1].
double RegularizedIncompleteBeta(double x, double a, double b);

}  // namespace ribo
