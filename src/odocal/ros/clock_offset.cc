#include "odocal/ros/clock_offset.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "Eigen/Dense"
#include "odocal/util/lagged_sums.h"

namespace odocal::internal {
namespace {

// The coarse grid, the fine steps around its peak and the final bracket;
// the half window of
// the central differences (a sensor's yaw over one 20 ms step is mostly
// its noise); the least correlation that shows a peak.
constexpr double kGrid_s = 0.02;
constexpr double kFineStep_s = 0.001;
constexpr double kFinalStep_s = 1e-5;
constexpr double kRateHalfWindow_s = 0.1;
constexpr double kMinCorrelation = 0.8;
// A wheels' yaw rate varying less than this (std, about 1 deg/s) shows no
// offset: a drive straight ahead, or one steady circle.
constexpr double kMinYawRateStd_rad_s = 0.02;
// Another local peak this far from the best one and within this margin of
// it makes the offset ambiguous (a drive that repeats itself).
constexpr double kAmbiguitySeparation_s = 0.5;
constexpr double kAmbiguityMargin = 0.05;
// Lags that overlap fewer grid points (5 s) are not compared; nor fine
// offsets with fewer windows.
constexpr int kMinOverlap = 250;
constexpr int kMinFineWindows = 20;

// Linear interpolation of values over times, at times that mostly
// increase.
class Interpolator {
 public:
  Interpolator(const std::vector<double>& t_s, const std::vector<double>& v)
      : t_s_(t_s), v_(v) {}

  double At(double t_s) {
    while (i_ > 0 && t_s_[i_] > t_s) --i_;
    while (i_ + 2 < t_s_.size() && t_s_[i_ + 1] <= t_s) ++i_;
    const double span_s = t_s_[i_ + 1] - t_s_[i_];
    const double f = span_s > 0.0 ? (t_s - t_s_[i_]) / span_s : 0.0;
    return v_[i_] + f * (v_[i_ + 1] - v_[i_]);
  }

 private:
  const std::vector<double>& t_s_;
  const std::vector<double>& v_;
  size_t i_ = 0;
};

// Yaw rates by central differences, at times inside the series' span.
class RateSampler {
 public:
  RateSampler(const std::vector<double>& t_s, const std::vector<double>& yaw)
      : t_s_(t_s), before_(t_s, yaw), after_(t_s, yaw) {}

  bool Inside(double t_s) const {
    return t_s - kRateHalfWindow_s >= t_s_.front() &&
           t_s + kRateHalfWindow_s <= t_s_.back();
  }
  double RateAt(double t_s) {
    return (after_.At(t_s + kRateHalfWindow_s) -
            before_.At(t_s - kRateHalfWindow_s)) /
           (2.0 * kRateHalfWindow_s);
  }

 private:
  const std::vector<double>& t_s_;
  Interpolator before_, after_;
};

// The rates of a series on the grid t = k * kGrid_s.
GridSeries RatesOnGrid(const std::vector<double>& t_s,
                       const std::vector<double>& yaw_rad) {
  GridSeries out;
  RateSampler sampler(t_s, yaw_rad);
  out.first_k = long(std::ceil((t_s.front() + kRateHalfWindow_s) / kGrid_s));
  // Rounding can put the first grid point a hair outside.
  if (!sampler.Inside(out.first_k * kGrid_s)) ++out.first_k;
  for (long k = out.first_k; sampler.Inside(k * kGrid_s); ++k) {
    out.values.push_back(sampler.RateAt(k * kGrid_s));
  }
  return out;
}

// How well the sensor's mean yaw rate over windows between its own
// readings (from each reading to the first one 2 kRateHalfWindow_s later)
// is a linear function of the two wheels' mean angular rates over the same
// windows less 'offset_s' (the fraction of its variance explained, R^2):
// the sensor's headings are used as read, only the wheels' angles are
// interpolated, and the fit holds for any wheel radii, wheelbase and
// constant rate bias, so that the true offset explains all of it.
double WindowFitAt(const WheelSeries& wheels,
                   const YawSeries& sensor,
                   double offset_s) {
  Interpolator left0(wheels.t_s, wheels.left_rad);
  Interpolator left1(wheels.t_s, wheels.left_rad);
  Interpolator right0(wheels.t_s, wheels.right_rad);
  Interpolator right1(wheels.t_s, wheels.right_rad);
  // Sums of (1, l, r, s) x (1, l, r, s).
  Eigen::Matrix4d sums = Eigen::Matrix4d::Zero();
  const std::vector<double>& t_s = sensor.t_s;
  size_t j = 0;
  for (size_t i = 0; i < t_s.size(); ++i) {
    while (j < t_s.size() && t_s[j] < t_s[i] + 2.0 * kRateHalfWindow_s) ++j;
    if (j >= t_s.size()) break;
    const double from_s = t_s[i] - offset_s, to_s = t_s[j] - offset_s;
    if (from_s < wheels.t_s.front() || to_s > wheels.t_s.back()) continue;
    const double span_s = t_s[j] - t_s[i];
    const Eigen::Vector4d row(1.0,
                              (left1.At(to_s) - left0.At(from_s)) / span_s,
                              (right1.At(to_s) - right0.At(from_s)) / span_s,
                              (sensor.yaw_rad[j] - sensor.yaw_rad[i]) / span_s);
    sums += row * row.transpose();
  }
  const double n = sums(0, 0);
  if (n < kMinFineWindows) return 0.0;
  // Centred second moments.
  const Eigen::Matrix3d c = sums.bottomRightCorner<3, 3>() -
                            sums.block<3, 1>(1, 0) * sums.block<1, 3>(0, 1) / n;
  const Eigen::Matrix2d xx = c.topLeftCorner<2, 2>();
  const Eigen::Vector2d xy = c.block<2, 1>(0, 2);
  const double yy = c(2, 2);
  if (!(yy > 0.0) || !(xx.determinant() > 1e-12 * xx.trace() * xx.trace())) {
    return 0.0;
  }
  return xy.dot(xx.ldlt().solve(xy)) / yy;
}

bool Refuse(std::string* reason, const char* format, double a, double b) {
  char buffer[300];
  std::snprintf(buffer, sizeof(buffer), format, a, b);
  *reason = buffer;
  return false;
}

// Refuses a coarse peak that cannot be trusted (see the header).
bool CheckCoarsePeak(const std::vector<double>& correlation,
                     long best,
                     long max_lag,
                     std::string* reason) {
  double lowest = 0.0;
  for (double c : correlation) lowest = std::min(lowest, c);
  const double peak = correlation[best];
  if (!(peak >= kMinCorrelation)) {
    Refuse(reason,
           "the yaw rates of the wheels and the sensor do not correlate "
           "within +-%.3g s (peak %.2f < 0.8",
           max_lag * kGrid_s,
           peak);
    if (-lowest >= kMinCorrelation) {
      char buffer[160];
      std::snprintf(buffer,
                    sizeof(buffer),
                    "; %.2f the other way: a sensor frame upside down, or "
                    "the wheels swapped?",
                    lowest);
      *reason += buffer;
    }
    *reason += ")";
    return false;
  }
  if (-lowest > peak + kAmbiguityMargin) {
    return Refuse(reason,
                  "the sensor's yaw turns against the wheels' more than with "
                  "them (correlation %.2f, %.2f the other way): a sensor "
                  "frame upside down, or the wheels swapped?",
                  peak,
                  lowest);
  }
  if (best == 0 || best == long(correlation.size()) - 1) {
    return Refuse(reason,
                  "the yaw rates correlate best at the end of the search "
                  "window (%+.2f s, correlation %.2f)",
                  (best - max_lag) * kGrid_s,
                  peak);
  }
  const long separation = long(std::lround(kAmbiguitySeparation_s / kGrid_s));
  for (long i = 1; i + 1 < long(correlation.size()); ++i) {
    if (std::abs(i - best) < separation) continue;
    const double c = correlation[i];
    if (c >= correlation[i - 1] && c >= correlation[i + 1] &&
        c >= peak - kAmbiguityMargin) {
      return Refuse(reason,
                    "the yaw rates correlate nearly as well at %+.2f s as at "
                    "the peak (%.2f): a drive that repeats itself",
                    (i - max_lag) * kGrid_s,
                    c);
    }
  }
  return true;
}

double StdOf(const std::vector<double>& values) {
  double sum = 0.0, squares = 0.0;
  for (double v : values) {
    sum += v;
    squares += v * v;
  }
  const double n = double(values.size());
  return n > 1 ? std::sqrt(std::max(0.0, squares / n - (sum / n) * (sum / n)))
               : 0.0;
}

}  // namespace

bool EstimateClockOffset(const WheelSeries& wheels,
                         const YawSeries& sensor,
                         double max_abs_s,
                         ClockOffsetEstimate* estimate,
                         std::string* reason) {
  if (wheels.t_s.size() < 2 || sensor.t_s.size() < 2) {
    *reason = "too few samples to compare the yaw rates";
    return false;
  }
  const GridSeries wheel = RatesOnGrid(wheels.t_s, wheels.nominal_yaw_rad);
  const GridSeries seen = RatesOnGrid(sensor.t_s, sensor.yaw_rad);
  const double spread = StdOf(wheel.values);
  if (!(spread >= kMinYawRateStd_rad_s)) {
    return Refuse(reason,
                  "the wheels' yaw rate hardly varies (std %.3g rad/s < "
                  "%.2g): a drive without changing turns shows no offset",
                  spread,
                  kMinYawRateStd_rad_s);
  }
  const long max_lag = long(std::floor(max_abs_s / kGrid_s));
  // Pearson's correlation per lag, each over its own overlap: one
  // recording, whose sensor may carry a rate bias.
  const std::vector<PairSums> sums = LaggedPairSums(wheel, seen, max_lag);
  std::vector<double> correlation(sums.size(), 0.0);
  long best = 0;
  for (long i = 0; i < long(sums.size()); ++i) {
    correlation[i] = sums[i].Correlation(kMinOverlap);
    if (correlation[i] > correlation[best]) best = i;
  }
  if (!CheckCoarsePeak(correlation, best, max_lag, reason)) return false;
  estimate->correlation = correlation[best];
  // Fine steps within one coarse step either way, then a parabola.
  const double coarse_s = (best - max_lag) * kGrid_s;
  const int steps = int(std::lround(kGrid_s / kFineStep_s));
  std::vector<double> fine(2 * steps + 1);
  int top = 0;
  for (int i = 0; i <= 2 * steps; ++i) {
    fine[i] = WindowFitAt(wheels, sensor, coarse_s + (i - steps) * kFineStep_s);
    if (fine[i] > fine[top]) top = i;
  }
  // Golden-section search within one step of the best: the peak of a
  // noise-free recording is a kink, which a parabola would miss by up to
  // half a step.
  const auto at = [&](double offset_s) {
    return WindowFitAt(wheels, sensor, offset_s);
  };
  constexpr double kGolden = 0.6180339887498949;
  double lo = coarse_s + (top - steps - 1) * kFineStep_s;
  double hi = lo + 2.0 * kFineStep_s;
  double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
  double f1 = at(x1), f2 = at(x2);
  while (hi - lo > kFinalStep_s) {
    if (f1 >= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kGolden * (hi - lo);
      f1 = at(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kGolden * (hi - lo);
      f2 = at(x2);
    }
  }
  estimate->clock_offset_s = 0.5 * (lo + hi);
  estimate->fit = std::max(f1, f2);
  return true;
}

}  // namespace odocal::internal
