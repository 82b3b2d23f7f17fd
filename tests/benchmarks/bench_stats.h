// The statistics and number formatting the benchmark executables' tables
// share (random_bench, random_ompl, optimizer_bench, ompl_comparison).
#ifndef PATHWARP_TESTS_BENCHMARKS_BENCH_STATS_H_
#define PATHWARP_TESTS_BENCHMARKS_BENCH_STATS_H_

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace pathwarp::bench {

// the median; NaN for no values
inline double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// the nearest-rank percentile, p in (0, 1]; NaN for no values
inline double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t rank = static_cast<size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::clamp<size_t>(rank, 1, v.size()) - 1];
}

// v in a printf format (one double), "-" when it is not finite
inline std::string Fmt(double v, const char* format = "%.3g") {
  if (!std::isfinite(v)) return "-";
  char b[48];
  std::snprintf(b, sizeof(b), format, v);
  return b;
}

}  // namespace pathwarp::bench

#endif  // PATHWARP_TESTS_BENCHMARKS_BENCH_STATS_H_
