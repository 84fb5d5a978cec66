// Summaries and t-tests against hand computations and textbook quantiles of the t distribution.
#include "master/report/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ribo {
namespace {

TEST(Summarize, MeanSampleSdAndRange) {
  const SampleSummary s = Summarize({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(s.n, 8u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.sd, std::sqrt(32.0 / 7.0), 1e-12);
  EXPECT_EQ(s.min, 2.0);
  EXPECT_EQ(s.max, 9.0);
  EXPECT_EQ(Summarize({3.0}).sd, 0.0);
  EXPECT_EQ(Summarize({}).n, 0u);
}

TEST(IncompleteBeta, ClosedForms) {
  for (double x : {0.0, 0.1, 0.37, 0.5, 0.93, 1.0}) {
    EXPECT_NEAR(RegularizedIncompleteBeta(x, 1, 1), x, 1e-13);
    EXPECT_NEAR(RegularizedIncompleteBeta(x, 3, 1), x * x * x, 1e-13);
    EXPECT_NEAR(RegularizedIncompleteBeta(x, 1, 2), 1 - (1 - x) * (1 - x), 1e-13);
  }
  EXPECT_NEAR(RegularizedIncompleteBeta(0.5, 7.5, 7.5), 0.5, 1e-13);
}

TEST(TPValue, TextbookQuantiles) {
  // Two-sided 5% and 1% critical values of Student's t.
  EXPECT_NEAR(TwoSidedTPValue(12.706205, 1), 0.05, 1e-6);
  EXPECT_NEAR(TwoSidedTPValue(2.306004, 8), 0.05, 1e-6);
  EXPECT_NEAR(TwoSidedTPValue(-2.306004, 8), 0.05, 1e-6);
  EXPECT_NEAR(TwoSidedTPValue(3.355387, 8), 0.01, 1e-6);
  EXPECT_NEAR(TwoSidedTPValue(1.990847, 78), 0.05, 1e-6);
  EXPECT_NEAR(TwoSidedTPValue(0.0, 5), 1.0, 1e-15);
  EXPECT_NEAR(TwoSidedTPValue(1.959964, 1e7), 0.05, 1e-6);  // The normal limit.
}

TEST(TTests, HandComputedExample) {
  const std::vector<double> a = {1, 2, 3, 4, 5};   // Mean 3, variance 2.5.
  const std::vector<double> b = {2, 4, 6, 8, 10};  // Mean 6, variance 10.
  const auto student = StudentTTest(a, b);
  ASSERT_TRUE(student.has_value());
  // Pooled variance 6.25: t = -3 / (2.5 sqrt(2/5)).
  EXPECT_NEAR(student->t, -3.0 / (2.5 * std::sqrt(0.4)), 1e-12);
  EXPECT_DOUBLE_EQ(student->df, 8.0);
  EXPECT_NEAR(student->p, TwoSidedTPValue(student->t, 8), 1e-15);
  EXPECT_GT(student->p, 0.05);
  EXPECT_LT(student->p, 0.1);
  const auto welch = WelchTTest(a, b);
  ASSERT_TRUE(welch.has_value());
  EXPECT_NEAR(welch->t, -3.0 / std::sqrt(0.5 + 2.0), 1e-12);
  EXPECT_NEAR(welch->df, 6.25 / (0.25 / 4 + 4.0 / 4), 1e-12);  // Welch-Satterthwaite.
  EXPECT_GT(welch->p, student->p);                             // Fewer degrees of freedom, same t.
}

TEST(TTests, UndefinedCasesAreEmpty) {
  EXPECT_FALSE(StudentTTest({1.0}, {1.0, 2.0}).has_value());
  EXPECT_FALSE(WelchTTest({1.0, 2.0}, {3.0}).has_value());
  EXPECT_FALSE(StudentTTest({1.0, 1.0}, {2.0, 2.0}).has_value());
  EXPECT_FALSE(WelchTTest({1.0, 1.0}, {2.0, 2.0}).has_value());
}

TEST(TPValue, UpperTailIsHalfTheTwoSidedOneOnItsSide) {
  EXPECT_NEAR(UpperTPValue(2.306004, 8), 0.025, 1e-6);
  EXPECT_NEAR(UpperTPValue(-2.306004, 8), 0.975, 1e-6);
  EXPECT_NEAR(UpperTPValue(0.0, 8), 0.5, 1e-15);
}

TEST(OneSampleTTest, AgainstHandComputation) {
  // Mean 5, sd sqrt(32/7), n 8: t = (5 - 4) / (sd / sqrt(8)).
  const auto test = OneSampleTTest({2, 4, 4, 4, 5, 5, 7, 9}, 4.0);
  ASSERT_TRUE(test.has_value());
  EXPECT_NEAR(test->t, 1.0 / std::sqrt(32.0 / 7.0 / 8.0), 1e-12);
  EXPECT_EQ(test->df, 7.0);
  EXPECT_FALSE(OneSampleTTest({3.0}, 1.0).has_value());
  EXPECT_FALSE(OneSampleTTest({3.0, 3.0}, 1.0).has_value());  // No spread: undefined.
}

TEST(BinomialUpperTail, SumsOfTheProbabilityMassFunction) {
  // n = 10, p = 0.5: P(X >= 8) = (45 + 10 + 1) / 1024.
  EXPECT_NEAR(BinomialUpperTail(8, 10, 0.5), 56.0 / 1024.0, 1e-14);
  EXPECT_NEAR(BinomialUpperTail(1, 3, 0.2), 1 - 0.8 * 0.8 * 0.8, 1e-14);
  EXPECT_EQ(BinomialUpperTail(0, 5, 0.3), 1.0);
  EXPECT_EQ(BinomialUpperTail(6, 5, 0.3), 0.0);
  EXPECT_NEAR(BinomialUpperTail(5, 5, 0.3), std::pow(0.3, 5), 1e-16);
}

}  // namespace
}  // namespace ribo
