// Simulated trajectory sessions whose ground truth is a sensor mounted at a
// known pose S = T_b_s on the true robot, stamped on its own clock, in a
// world frame of its own, at several samples per wheel sample, with slip and
// motion-capture noise (docs/refinement.md, "Sensor mount and clock").
//
// Written from CONVENTIONS §2 directly: each wheel sample is an exact arc of
// the true wheel arcs, split into equal sub-arcs for the truth's samples (a
// wheel turns at a constant rate inside a sample), and the sensor's pose is
// T_w_b0 * T_b0_b(t) * S. Nothing of the refinement is used.
#ifndef ODOCAL_TESTS_TEST_UTIL_SENSOR_SESSION_H_
#define ODOCAL_TESTS_TEST_UTIL_SENSOR_SESSION_H_

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/dataset.h"
#include "odocal/types.h"

namespace odocal::testing {

// Constant wheel rates for 'samples' wheel samples of 0.1 s (counts per
// sample; 424 counts = 0.02 m on the paper robot's 0.15 m wheel).
struct Leg {
  int samples;
  double left, right;
};

struct SensorSession {
  std::vector<std::vector<Leg>> runs;
  ErrorParams truth{1.0, 1.0, 1.0};
  Pose2 T_b_s;                  // The sensor's mount.
  double clock_offset_s = 0.0;  // Truth stamp minus wheel stamp.
  double slip_std = 0.0;        // Multiplicative, per wheel sample and wheel.
  double truth_position_std_m = 0.0;
  double truth_yaw_std_rad = 0.0;
  int truth_per_sample = 5;      // Truth samples per wheel sample.
  Pose2 T_w_b0{1.5, -0.7, 0.4};  // The robot's start in the truth's world.
  // A mecanum base strafing on the straights: there the base also moves
  // this far sideways (+y of b) per wheel sample, which no differential
  // drive does (and no mount explains, as it does not happen on the arcs).
  double sideways_m_per_sample = 0.0;
  uint64_t seed = 1;
};

// A rest-free figure-8: 'loops' times a left circle-ish arc then a right
// one, with short straights between, never stopping.
inline std::vector<Leg> FigureEight(int loops) {
  const double fast = 548.0, slow = 300.0, straight = 424.0;
  std::vector<Leg> legs;
  for (int i = 0; i < loops; ++i) {
    legs.push_back({10, straight, straight});
    legs.push_back({70, slow, fast});
    legs.push_back({10, straight, straight});
    legs.push_back({70, fast, slow});
  }
  return legs;
}

inline Pose2 Compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw_rad), s = std::sin(a.yaw_rad);
  return {a.x_m + c * b.x_m - s * b.y_m,
          a.y_m + s * b.x_m + c * b.y_m,
          a.yaw_rad + b.yaw_rad};
}

inline Dataset SimulateSensorSession(const SensorSession& session) {
  Dataset dataset;
  dataset.name = "sensor-session";
  dataset.type = ExperimentType::kTrajectories;
  dataset.robot = PaperRobot();
  const auto scales = internal::WheelScalesFromErrors(
      dataset.robot, session.truth.e_b, session.truth.e_d, session.truth.e_s);
  std::mt19937_64 rng(session.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  const auto truth_sample = [&](double t_s, const internal::Pose2T<double>& b) {
    Pose2 T_w_s = Compose(Compose(session.T_w_b0, {b.x_m, b.y_m, b.yaw_rad}),
                          session.T_b_s);
    T_w_s.x_m += session.truth_position_std_m * unit(rng);
    T_w_s.y_m += session.truth_position_std_m * unit(rng);
    T_w_s.yaw_rad = std::remainder(
        T_w_s.yaw_rad + session.truth_yaw_std_rad * unit(rng), 2.0 * M_PI);
    return TrajectorySample{t_s + session.clock_offset_s, T_w_s};
  };
  double t_s = 0.0;
  for (size_t r = 0; r < session.runs.size(); ++r) {
    DatasetRun run;
    run.id = "run-" + std::to_string(r + 1);
    run.encoders = {EncoderSample{t_s, 0, 0}};
    internal::Pose2T<double> T_b0_b;
    run.ground_truth.push_back(truth_sample(t_s, T_b0_b));
    for (const Leg& leg : session.runs[r]) {
      for (int k = 0; k < leg.samples; ++k) {
        const EncoderSample last = run.encoders.back();
        run.encoders.push_back({last.t_s + 0.1,
                                last.left_ticks + int64_t(leg.left),
                                last.right_ticks + int64_t(leg.right)});
        const double left_m = scales.left_m_per_count * leg.left *
                              (1.0 + session.slip_std * unit(rng));
        const double right_m = scales.right_m_per_count * leg.right *
                               (1.0 + session.slip_std * unit(rng));
        const int n = session.truth_per_sample;
        for (int j = 1; j <= n; ++j) {
          internal::StepExactArc(
              left_m / n, right_m / n, scales.wheelbase_m, &T_b0_b);
          const double side_m =
              leg.left == leg.right ? session.sideways_m_per_sample / n : 0.0;
          T_b0_b.x_m -= std::sin(T_b0_b.yaw_rad) * side_m;
          T_b0_b.y_m += std::cos(T_b0_b.yaw_rad) * side_m;
          run.ground_truth.push_back(
              truth_sample(last.t_s + 0.1 * j / n, T_b0_b));
        }
      }
    }
    t_s = run.encoders.back().t_s + 1.0;
    dataset.runs.push_back(std::move(run));
  }
  return dataset;
}

}  // namespace odocal::testing

#endif  // ODOCAL_TESTS_TEST_UTIL_SENSOR_SESSION_H_
