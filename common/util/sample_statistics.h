// Medians and quantiles of samples, and how closely two paired samples agree: rank correlation
// (what selection sees) and median absolute difference (what offspring shares see), as the
// engine comparison test and the agreement benchmark measure it. Pure math.
#pragma once

#include <vector>

namespace ribo {

// Each needs a non-empty sample; the paired functions need samples of the same size.
double Mean(const std::vector<double>& v);
double Median(std::vector<double> v);
// The q-quantile (q in [0, 1]) by the nearest rank below: v[floor(q * (n - 1))] of the sorted v.
double Quantile(std::vector<double> v, double q);

// Spearman's rank correlation of paired samples (ties ranked by position); 1 for identical
// orders, -1 for reversed ones. Needs at least two values.
double Spearman(const std::vector<double>& a, const std::vector<double>& b);
// Median of |a[i] - b[i]|.
double MedianAbsDifference(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace ribo
