// The passes over a problem's logs at a parameter point, in doubles: values,
// or values with their analytic Jacobian, each through the steps of the one
// kinematics template (MakeArcIncrement / MidHeadingOf / AdvanceArcState,
// diff_drive_kinematics.h) and equal to it to the bit.
//
// The logs are indexed once into their distinct count increments; a pass
// makes the parts of a step that depend on the increment alone once per
// distinct increment (a table), and every sample reads them. Four logs (or,
// for the grid screen's values, four parameter points) share one AVX2
// register where the CPU has AVX2, two share an SSE2 register elsewhere
// (Lanes<N>, lanes.h), each lane doing its own pass's double
// operations: both widths are equal to the bit.
//
// Units & frames: metres, radians, encoder counts; poses from the origin of
// each log (frame b0).
//
// The analytic Jacobian (IntegrateWithJacobian) carries d(x, y, theta) /
// dE_d forward through the steps of the one kinematics template
// (MakeArcIncrement / MidHeadingOf / AdvanceArcState,
// diff_drive_kinematics.h), in doubles. Per step, with k_L, k_R the wheel
// scales, b the wheelbase, l, r the counts, h = dtheta / 2, c the chord,
// phi = theta + h the mid heading:
//   d ds / dE_d = (k_R' r + k_L' l) / 2,  d h / dE_d = (k_R' r - k_L' l) / (2
//   b) k_L' = d k_L / dE_d = -k_L / (E_d + 1),  k_R' = k_R / (E_d (E_d + 1)) d
//   c      = d ds sinc(h) + ds sinc'(h) d h d x     += d c cos(phi) - c
//   sin(phi) (d theta + d h) d y     += d c sin(phi) + c cos(phi) (d theta + d
//   h) d theta += 2 d h
// E_b changes no wheel arc (d ds / dE_b = 0) and scales every half-turn, so
// every heading along the path, as 1 / E_b (d h / dE_b = -h / E_b,
// d phi / dE_b = -phi / E_b); its column is two sums carried instead:
//   d x / dE_b = -(1 / E_b) sum (a cos(phi) - phi c sin(phi)),
//   d y / dE_b = -(1 / E_b) sum (a sin(phi) + phi c cos(phi)),
//   a = ds sinc'(h) h,   d theta / dE_b = -theta / E_b.
// E_s scales the wheel arcs as E_b scales the wheelbase, so the pose is
// homogeneous in (E_s, E_b) (positions of degree 1, heading of degree 0) and
// Euler's identity gives the third column without carrying it:
//   d x / dE_s = (x - E_b d x / dE_b) / E_s,  d theta / dE_s = -E_b d theta
//   / dE_b / E_s.
#ifndef ODOCAL_REFINE_PASSES_INDEXED_PASSES_H_
#define ODOCAL_REFINE_PASSES_INDEXED_PASSES_H_

#include <vector>

#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/refine/passes/logs.h"
#include "odocal/types.h"

namespace odocal::internal {

// The register width of a pass: kWidest is four lanes (AVX2) when this CPU
// has AVX2 and two otherwise; kTwo is two lanes (SSE2, baseline x86-64)
// everywhere. The results do not depend on it (to the bit).
enum class LaneWidth { kWidest, kTwo };

// kWidest when this CPU runs four lanes, else kTwo.
LaneWidth WidestLaneWidth();

// The sin/cos of a value pass's tables: kLibm (std::sin, std::cos: equal to
// the template to the bit) or kPolynomial (PolynomialSinCos, screen.h:
// N points' tables in one pass of vector operations, within
// kPolynomialSinCosError of libm; the grid screen's compressed logs).
enum class Trigonometry { kLibm, kPolynomial };

// IntegrateIncrements(increments, WheelScalesFromErrors(nominal, errors))
// of every log from the origin, the value in .a (equal to the double pass to
// the last bit: the same template steps) and d/d[E_b, E_d, E_s] in .v
// (analytic). errors: [E_b, E_d, E_s] (types.h layout), all > 0.
void IntegrateWithJacobian(const IndexedLogs& logs,
                           const RobotParams& nominal,
                           const double* errors,
                           std::vector<Pose2T<ErrorJet>>* poses,
                           LaneWidth width = LaneWidth::kWidest);
// The same for one log not yet indexed (indexes it first).
Pose2T<ErrorJet> IntegrateWithJacobian(
    const std::vector<CountIncrement>& increments,
    const RobotParams& nominal,
    const double* errors);

// The values of every log of 'logs' at each of 'points' ([E_b, E_d, E_s]
// each), into poses[point][log] (flat, num_logs() per point): 2 N points
// at a time (two registers of N lanes), the rest one by one with the logs in
// the lanes. With kLibm every pose equals the template's to the bit; with
// kPolynomial every step's sin/cos is within kPolynomialSinCosError of it,
// and the result is the same in either way of running (to the bit).
void IntegrateValuesAt(const IndexedLogs& logs,
                       const RobotParams& nominal,
                       const std::vector<const double*>& points,
                       std::vector<Pose2T<double>>* poses,
                       LaneWidth width = LaneWidth::kWidest,
                       Trigonometry trig = Trigonometry::kLibm);

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_PASSES_INDEXED_PASSES_H_
