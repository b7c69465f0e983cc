#pragma once
// Campaign statistics: exact (Clopper-Pearson) binomial bounds and order statistics. Pure functions.
#include <vector>

namespace fsvf::campaign {

/// P(X <= k) for X ~ Binomial(n, p) (log-space terms, exact to ~1e-12 for n up to 1e5).
[[nodiscard]] double BinomialCdf(int k, int n, double p);
/// One-sided upper confidence bound on the failure probability after k failures in n trials
/// (Clopper-Pearson): the p with P(X <= k; n, p) = 1 - confidence, by bisection; 1 if k >= n,
/// and 1 for n = 0 (nothing known). k = 0: 1 - (1 - confidence)^(1/n).
[[nodiscard]] double ClopperPearsonUpper(int k, int n, double confidence = 0.95);

struct Stats {
  double median = 0, mean = 0, max = 0, min = 0;
  int count = 0;
};
/// Median (mean of the two middle values for an even count), mean, max, min; all 0 when empty.
[[nodiscard]] Stats Describe(std::vector<double> v);

}  // namespace fsvf::campaign
