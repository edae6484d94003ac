// The UMBmark run simulator (CONVENTIONS §4 and §7).
//
// Units & frames: metres, radians, seconds. Each run starts at the origin of
// its frame heading +x. A CW run drives the square in y <= 0 turning right;
// a CCW run its mirror image in y >= 0 turning left.
#ifndef ODOCAL_SIMULATION_H_
#define ODOCAL_SIMULATION_H_

#include <cstdint>
#include <string>
#include <vector>

#include "odocal/dataset.h"
#include "odocal/odometry.h"  // CommandedSquareCounts.
#include "odocal/types.h"

namespace odocal {

struct SimulationOptions {
  RobotParams nominal;  // Must be set (PaperRobot() for the paper's).
  ErrorParams errors;   // True systematic errors (E_s is used too).
  DiameterModel diameter_model = DiameterModel::kAvg;
  double side_m = 4.0;
  int runs_per_direction = 5;
  double speed_mps = 0.2;
  double dt_s = 0.1;
  // Std of the per-sample multiplicative slip on each wheel's true arc.
  double slip_std = 0.0;
  // Std of the Gaussian noise on each axis of the measured final position.
  double endpoint_std_m = 0.0;
  // Std of the noise on the measured final yaw; < 0: yaw is not measured.
  double yaw_std_rad = -1.0;
  uint64_t seed = 1;
  std::string name = "simulated";

  bool IsValid(std::string* error) const;
};

// Simulates runs_per_direction CW runs, then as many CCW runs: commanded
// counts from the nominal robot, the true pose from the same counts
// integrated with the actual robot (with slip), and the measured end from the
// true end (with endpoint noise). Random numbers come from one
// std::mt19937_64 seeded with 'seed', drawn in this order: per run, per
// sample, left then right slip (only when slip_std > 0); then x, y (only when
// endpoint_std_m > 0) and yaw (only when yaw_std_rad > 0) end noise.
bool SimulateUmbmark(const SimulationOptions& options,
                     Dataset* dataset,
                     std::string* error);

// The drive of a relative-motions session: arcs of random speed and turn
// rate, turns on the spot only, or straight lines only (docs/methods.md,
// "Relative motions": what each observes).
enum class MotionPath { kMixed, kTurnsOnly, kStraightsOnly };

// A relative-motions session (CONTRACT, "Relative motions"): each interval
// records the wheels' rotations (commanded from the nominal robot) and the
// motion of a sensor mounted at sensor_mount that the actual robot made
// (core/relative_motion_model.h), measured with noise; a fraction of the
// intervals are gross outliers (a scan matcher's failures). yaw_only: the
// sensor is a gyro (yaw alone, with a constant rate bias).
struct MotionSimulationOptions {
  RobotParams nominal;  // Must be set; counts_per_rev is ignored.
  ErrorParams errors;   // True systematic errors, E_s included.
  Pose2 sensor_mount;   // T_b_s, any yaw.
  MotionPath path = MotionPath::kMixed;
  int runs = 1;
  int intervals_per_run = 1000;
  double interval_s = 0.8;
  double max_speed_mps = 0.3;
  double max_yaw_rate_rad_s = 0.8;
  // Std of the multiplicative slip on each wheel's true arc, per interval.
  double slip_std = 0.0;
  // Stds of the sensor's measured motion per interval: each position axis
  // (m) and yaw (rad).
  double motion_position_std_m = 0.002;
  double motion_yaw_std_rad = 0.002;
  double outlier_fraction = 0.0;  // [0, 1): intervals with a gross error.
  bool yaw_only = false;
  double gyro_bias_rad_s = 0.0;  // yaw_only: the gyro's rate bias.
  uint64_t seed = 1;
  std::string name = "simulated";

  bool IsValid(std::string* error) const;
};

// Simulates 'runs' runs of intervals_per_run intervals of interval_s each
// into a Dataset of kind kRelativeMotions (robot = nominal with
// counts_per_rev = 2 pi; truth = errors, avg diameter model; the mount and
// the gyro bias are not stored: the caller holds them in 'options'). Per
// interval: a commanded speed and yaw rate (kMixed: each uniform in
// [-max, max]; kTurnsOnly / kStraightsOnly: the one non-zero of them with a
// magnitude uniform in [0.3, 1] of its max and a random sign), the wheel
// rotations that command gives on the nominal robot, each rotation times
// (1 + slip_std N) on the actual one, the sensor motion PredictSensorMotion
// of the actual robot and mount, plus noise: x, y, yaw each with its std
// (yaw_only: dx = dy = 0 and dyaw = true yaw + gyro_bias_rad_s dt + noise).
// With probability outlier_fraction the measurement is replaced by a gross
// error, a failed scan match: x, y uniform in +-max(0.1, max_speed_mps
// interval_s) m, yaw uniform in +-max(0.1, max_yaw_rate_rad_s interval_s)
// rad (yaw_only: the yaw alone). Random numbers come from one std::mt19937_64
// seeded with 'seed', drawn in this order per interval: the command (two
// uniforms for kMixed, one otherwise), the slips (left, right; only when
// slip_std > 0), the noise (x, y, yaw; yaw only when yaw_only), then one
// uniform for the outlier draw and, for an outlier, yaw then x, y (only when
// outlier_fraction > 0).
bool SimulateRelativeMotions(const MotionSimulationOptions& options,
                             Dataset* dataset,
                             std::string* error);

}  // namespace odocal

#endif  // ODOCAL_SIMULATION_H_
