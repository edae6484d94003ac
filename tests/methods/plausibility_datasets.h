// The datasets of the plausibility tests (plausibility_test.cc,
// plausibility_steps_test.cc): simulated squares and trajectories that are
// clean, and the check that Calibrate refuses a dataset for a finding.
#ifndef ODOCAL_TESTS_METHODS_PLAUSIBILITY_DATASETS_H_
#define ODOCAL_TESTS_METHODS_PLAUSIBILITY_DATASETS_H_

#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "odocal/calibration.h"
#include "odocal/dataset.h"
#include "odocal/odometry.h"
#include "odocal/simulation.h"

namespace odocal::internal::plausibility_test {

// The paper's robot on a square with slip and endpoint noise (as
// datasets/sim-noisy-2m): clean data, nothing may be found.
inline Dataset NoisySquare(double side_m = 4.0,
                           double e_b = 1.01,
                           double e_d = 0.995) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.side_m = side_m;
  options.errors = {e_b, e_d, 1.0};
  options.slip_std = 0.002;
  options.endpoint_std_m = 0.05;
  options.runs_per_direction = 3;
  options.seed = 11;
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(SimulateUmbmark(options, &dataset, &error)) << error;
  return dataset;
}

// A trajectory dataset: the simulated squares' counts without labels, and
// as ground truth the actual robot's noise-free path from the same counts
// (the simulator's own true robot, ApplyErrors), on the encoders' clock.
inline Dataset TrajectoriesWithGroundTruth() {
  Dataset dataset = NoisySquare(2.0);
  dataset.type = ExperimentType::kTrajectories;
  const RobotParams actual =
      ApplyErrors(dataset.robot, dataset.truth, dataset.truth_model);
  for (DatasetRun& run : dataset.runs) {
    run.direction = Direction::kNone;
    run.has_end = false;
    const std::vector<Pose2> path = OdometryTrajectory(actual, run.encoders);
    run.ground_truth.clear();
    for (size_t i = 0; i < path.size(); ++i) {
      run.ground_truth.push_back({run.encoders[i].t_s, path[i]});
    }
  }
  return dataset;
}

// Every method is refused with 'finding' in its reason, so `odocal
// calibrate` exits 4 (CalibrationResult::IsUsable).
inline void ExpectCalibrateRefuses(const Dataset& dataset,
                                   const std::string& finding) {
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(dataset, CalibrationOptions(), &result, &error))
      << error;
  ASSERT_THAT(result.estimates, ::testing::Not(::testing::IsEmpty()));
  for (const MethodEstimate& estimate : result.estimates) {
    EXPECT_FALSE(estimate.usable) << estimate.method;
    EXPECT_THAT(estimate.reason, ::testing::HasSubstr("implausible input: "));
    EXPECT_THAT(estimate.reason, ::testing::HasSubstr(finding))
        << estimate.method;
  }
  std::string reason;
  EXPECT_FALSE(result.IsUsable(&reason));
  EXPECT_THAT(reason, ::testing::HasSubstr(finding));
}

}  // namespace odocal::internal::plausibility_test

#endif  // ODOCAL_TESTS_METHODS_PLAUSIBILITY_DATASETS_H_
