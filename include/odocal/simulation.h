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

}  // namespace odocal

#endif  // ODOCAL_SIMULATION_H_
