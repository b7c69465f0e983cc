#include "facility/campaign/stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace fsvf::campaign {

double BinomialCdf(int k, int n, double p) {
  if (k < 0) return 0.0;
  if (k >= n) return 1.0;
  if (p <= 0.0) return 1.0;
  if (p >= 1.0) return 0.0;
  const double lp = std::log(p), lq = std::log1p(-p);
  const double lgn = std::lgamma(n + 1.0);
  double sum = 0.0;
  for (int i = 0; i <= k; ++i) {
    sum += std::exp(lgn - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) + i * lp + (n - i) * lq);
  }
  return std::min(1.0, sum);
}

double ClopperPearsonUpper(int k, int n, double confidence) {
  if (n <= 0 || k >= n) return 1.0;
  const double alpha = 1.0 - confidence;
  // The CDF falls monotonically in p: find where it crosses alpha.
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (BinomialCdf(k, n, mid) > alpha) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

Stats Describe(std::vector<double> v) {
  Stats s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  s.median = n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(n);
  s.min = v.front();
  s.max = v.back();
  return s;
}

}  // namespace fsvf::campaign
