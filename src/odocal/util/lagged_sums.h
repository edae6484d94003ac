// The sums of a cross-correlation of two series sampled on one uniform grid,
// at every integer lag: the overlap of the two series at a lag, and the
// running sums of its pairs. The two clock-offset estimators build on it
// (refine's CoarseClockOffset, ground truth against the wheels over the
// runs of a dataset; ros's EstimateClockOffset, a motion sensor against the
// wheels over one recording); each normalises the sums and searches the
// peak in its own way (see their headers).
//
// Units & frames: none; grid indices k stand for the times k * step of the
// caller's grid, the lag in grid steps.
#ifndef ODOCAL_UTIL_LAGGED_SUMS_H_
#define ODOCAL_UTIL_LAGGED_SUMS_H_

#include <algorithm>
#include <cmath>
#include <vector>

namespace odocal::internal {

// A series on a uniform grid: values[i] at grid index first_k + i.
struct GridSeries {
  long first_k = 0;
  std::vector<double> values;
};

// Running sums of pairs (a, b), in the order they were added.
struct PairSums {
  int n = 0;
  double a = 0.0, b = 0.0, aa = 0.0, bb = 0.0, ab = 0.0;

  void Add(double x, double y) {
    ++n;
    a += x;
    b += y;
    aa += x * x;
    bb += y * y;
    ab += x * y;
  }
  // Pearson's correlation of the pairs; 0 with fewer than min_n pairs or
  // a series without variance.
  double Correlation(int min_n) const {
    if (n < min_n) return 0.0;
    const double va = aa - a * a / n, vb = bb - b * b / n;
    return va > 0.0 && vb > 0.0 ? (ab - a * b / n) / std::sqrt(va * vb) : 0.0;
  }
};

// Per lag in [-max_lag, max_lag] (element lag + max_lag) the sums of the
// pairs (a at grid index k, b at grid index k + lag) over every k where both
// have a value, added in increasing k.
inline std::vector<PairSums> LaggedPairSums(const GridSeries& a,
                                            const GridSeries& b,
                                            long max_lag) {
  std::vector<PairSums> sums(2 * max_lag + 1);
  const long size_a = long(a.values.size()), size_b = long(b.values.size());
  for (long lag = -max_lag; lag <= max_lag; ++lag) {
    // b's element j = i + shift pairs with a's element i.
    const long shift = a.first_k + lag - b.first_k;
    const long first = std::max(0L, -shift);
    const long end = std::min(size_a, size_b - shift);
    PairSums& at_lag = sums[lag + max_lag];
    for (long i = first; i < end; ++i) {
      at_lag.Add(a.values[i], b.values[i + shift]);
    }
  }
  return sums;
}

}  // namespace odocal::internal

#endif  // ODOCAL_UTIL_LAGGED_SUMS_H_
