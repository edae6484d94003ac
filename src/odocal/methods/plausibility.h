// Plausibility checks on a loaded dataset, run by Calibrate before any
// method: inputs that are wrong (a counter wrap, a swapped label, a side in
// the wrong unit, a frozen log, ground truth on another clock) must not be
// calibrated silently. Each finding is one line "run <id>: <what>; <fix>".
// A fatal finding means the data are wrong: no method is run. A warning
// means the data may still be right. Thresholds and their physics:
// docs/methods.md, "Plausibility checks".
//
// Units & frames: metres, radians, seconds, counts; headings are the
// nominal robot's integrated yaw, CCW positive (REP-103).
#ifndef ODOCAL_METHODS_PLAUSIBILITY_H_
#define ODOCAL_METHODS_PLAUSIBILITY_H_

#include <cstdint>
#include <string>
#include <vector>

#include "odocal/dataset.h"

namespace odocal::internal {

// No wheel of a robot that is calibrated on a UMBmark square or a motion
// capture floor rolls faster than this (fast AGVs and outdoor platforms
// drive 1-2 m/s); an encoder step beyond it in one sample is a counter
// wrap or a corrupt row. Fatal.
constexpr double kMaxWheelSpeed_mps = 5.0;
// Counts a step may exceed the speed bound by: one count of quantisation
// at each end of the sample.
constexpr int64_t kStepSlack_ticks = 2;
// A step this many times the log's median moving wheel speed is a glitch
// (a small counter wrap, a dropped row) unless the robot really sped up.
// Warning.
constexpr double kStepOverMedianFactor = 10.0;
// A square is four straights and four turns in place: 8 segments, 9
// samples, at the very least. Fatal below.
constexpr int kMinSquareSamples = 9;
// A wheel whose count range over a run stays within this did not move.
constexpr int64_t kFrozen_ticks = 2;
// Odometry path length of a square run over 4 x side_m. The mean wheel
// scale E_s of real wheels is within a few percent of 1; outside the
// refinement's E_s box [0.8, 1.25] warn, outside [0.5, 2] (a unit, a
// counts_per_rev off by quadrature x4, an aborted run) refuse.
constexpr double kSquarePathRatioFatalMin = 0.5;
constexpr double kSquarePathRatioFatalMax = 2.0;
constexpr double kSquarePathRatioWarnMin = 0.8;
constexpr double kSquarePathRatioWarnMax = 1.25;
// Encoder heading change of a square over its 2 pi: about E_b (robot
// steered by an external reference) or 1 (steered by its own encoders).
// Outside [0.5, 2] it is no square of this robot; outside the refinement's
// E_b box [0.8, 1.25] warn.
constexpr double kSquareTurnRatioFatalMin = 0.5;
constexpr double kSquareTurnRatioFatalMax = 2.0;
constexpr double kSquareTurnRatioWarnMin = 0.8;
constexpr double kSquareTurnRatioWarnMax = 1.25;
// Ground truth and encoders are compared on this many equal time windows;
// a run whose ground truth turns less than kMinTurnForComparison_rad in
// total (summed |heading increments|) is not compared. A cosine of the
// heading increments below kOppositeTurnCosine means the two turn opposite
// ways.
constexpr int kTurnComparisonWindows = 64;
constexpr double kMinTurnForComparison_rad = 1.5707963267948966;  // pi/2.
constexpr double kOppositeTurnCosine = -0.5;
// Fraction of a run's ground-truth time span that its encoder log covers:
// below kMinGroundTruthCoverage the two logs are on different clocks
// (fatal), below kWarnGroundTruthCoverage part of the ground truth has no
// counts (warning).
constexpr double kMinGroundTruthCoverage = 0.5;
constexpr double kWarnGroundTruthCoverage = 0.9;

struct PlausibilityFindings {
  std::vector<std::string> fatal;     // The data are wrong; do not calibrate.
  std::vector<std::string> warnings;  // The data may still be right.
};

// Every check of docs/methods.md "Plausibility checks" on 'dataset'. Runs
// without an encoder log (commanded counts) are generated from the nominal
// robot and are checked only against their ground truth. 'dataset.robot'
// must be valid (RobotParams::IsValid).
PlausibilityFindings CheckPlausibility(const Dataset& dataset);

// The heading change (rad, CCW positive) the nominal 'robot' integrates
// over 'log': (s_R - s_L) / b with s the wheel arcs.
double EncoderHeadingChangeRad(const RobotParams& robot,
                               const std::vector<EncoderSample>& log);

}  // namespace odocal::internal

#endif  // ODOCAL_METHODS_PLAUSIBILITY_H_
