#include "odocal/closed_form.h"

#include <cmath>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/closed/run_arcs.h"
#include "odocal/dataset.h"
#include "odocal/odometry.h"
#include "odocal/simulation.h"

namespace odocal {
namespace {

// Hand-derived values are written to 15 significant digits; they are exact
// functions of the inputs, so only double rounding separates them from the
// code's result.
constexpr double kHandDerivedTolerance = 1e-13;

// The hand-derivation inputs: L = 2 m, b_n = 0.4 m, D_a = 0.1 m and the
// centres of gravity x_cw = -0.06, x_ccw = 0.02, y_cw = -0.05, y_ccw = 0.03 m.
ReturnErrors HandErrors() {
  ReturnErrors errors;
  errors.num_cw = 1;
  errors.num_ccw = 1;
  errors.x_cw_m = -0.06;
  errors.x_ccw_m = 0.02;
  errors.y_cw_m = -0.05;
  errors.y_ccw_m = 0.03;
  return errors;
}

RobotParams HandRobot() {
  RobotParams robot = PaperRobot();
  robot.wheel_diameter_left_m = 0.1;
  robot.wheel_diameter_right_m = 0.1;
  robot.wheelbase_m = 0.4;
  robot.counts_per_rev = 1000.0;
  return robot;
}
constexpr double kHandSide_m = 2.0;

struct HandCase {
  ClosedFormMethod method;
  double alpha_rad;
  double beta_rad;
  double radius_m;
  double e_b;
  double e_d;
};

// Derivation (CONVENTIONS §5, -4L = -8 m, 16 L^2 = 64 m^2, pi b_n = 0.4 pi):
//   umbmark:   alpha = (-0.06 + 0.02)/-8 = 0.005,  beta = (-0.06 - 0.02)/-8
//              = 0.01
//   umbmark_y: alpha = (-0.05 - 0.03)/-8 = 0.01,   beta = (-0.05 + 0.03)/-8
//              = 0.0025
//   umbmark_xy: alpha = (0.005 + 0.01)/2 = 0.0075, beta = (0.01 + 0.0025)/2
//              = 0.00625
//   coupled:   alpha = 0.005 + 0.4 pi (-0.08)/64 = 0.005 - 0.0005 pi
//              = 0.00342920367320510
//   coupled_y: alpha = 0.01 + 0.4 pi (-0.02)/64 = 0.01 - 0.000125 pi
//              = 0.00960730091830128
//   coupled_xy: alpha = (0.00342920367320510 + 0.00960730091830128)/2
//              = 0.00651825229575319, beta = 0.00625
//   R = (L/2)/sin(beta/2) = 1/sin(beta/2):
//     beta 0.01 -> 1/sin(0.005) = 200.000833335764
//     beta 0.0025 -> 1/sin(0.00125) = 800.000208333371
//     beta 0.00625 -> 1/sin(0.003125) = 320.000520833927
//   E_d = (R + 0.2)/(R - 0.2):  200.2008333/199.8008333 = 1.00200199365199,
//     800.2002083/799.8002083 = 1.00050012490098,
//     320.2005208/319.8005208 = 1.00125077970154
//   E_b = (pi/2)/(pi/2 - alpha): alpha 0.005 -> 1.00319326333472,
//     0.01 -> 1.00640698586249, 0.0075 -> 1.00479755493021,
//     0.0034292036732051 -> 1.00218787520972,
//     0.00960730091830128 -> 1.00615383580019,
//     0.00651825229575319 -> 1.00416693962666.
const HandCase kHandCases[] = {
    {ClosedFormMethod::kUmbmark,
     0.005,
     0.01,
     200.000833335764,
     1.00319326333472,
     1.00200199365199},
    {ClosedFormMethod::kUmbmarkY,
     0.01,
     0.0025,
     800.000208333371,
     1.00640698586249,
     1.00050012490098},
    {ClosedFormMethod::kUmbmarkXy,
     0.0075,
     0.00625,
     320.000520833927,
     1.00479755493021,
     1.00125077970154},
    {ClosedFormMethod::kCoupled,
     0.0034292036732051,
     0.01,
     200.000833335764,
     1.00218787520972,
     1.00200199365199},
    {ClosedFormMethod::kCoupledY,
     0.00960730091830128,
     0.0025,
     800.000208333371,
     1.00615383580019,
     1.00050012490098},
    {ClosedFormMethod::kCoupledXy,
     0.00651825229575319,
     0.00625,
     320.000520833927,
     1.00416693962666,
     1.00125077970154},
};

TEST(EstimateClosedForm, MatchesHandDerivedValuesForEveryForm) {
  for (const HandCase& expected : kHandCases) {
    SCOPED_TRACE(ClosedFormMethodName(expected.method));
    ClosedFormEstimate estimate;
    std::string error;
    ASSERT_TRUE(EstimateClosedForm(expected.method,
                                   HandErrors(),
                                   kHandSide_m,
                                   HandRobot(),
                                   &estimate,
                                   &error))
        << error;
    EXPECT_NEAR(estimate.alpha_rad, expected.alpha_rad, kHandDerivedTolerance);
    EXPECT_NEAR(estimate.beta_rad, expected.beta_rad, kHandDerivedTolerance);
    // R is ~1e2..1e3 m: a relative tolerance.
    EXPECT_NEAR(estimate.radius_m,
                expected.radius_m,
                kHandDerivedTolerance * expected.radius_m);
    EXPECT_NEAR(estimate.e_b, expected.e_b, kHandDerivedTolerance);
    EXPECT_NEAR(estimate.e_d, expected.e_d, kHandDerivedTolerance);
    // Corrected robot: b = E_b b_n; avg model D_L = 2 D_a/(E_d + 1), which
    // with E_d = (R + b/2)/(R - b/2) is D_a (1 - b_n/(2R)) = 0.1 (1 - 0.2/R),
    // and D_R = D_a (1 + b_n/(2R)).
    EXPECT_NEAR(estimate.corrected.wheelbase_m,
                0.4 * expected.e_b,
                kHandDerivedTolerance);
    EXPECT_NEAR(estimate.corrected.wheel_diameter_left_m,
                0.1 * (1.0 - 0.2 / expected.radius_m),
                kHandDerivedTolerance);
    EXPECT_NEAR(estimate.corrected.wheel_diameter_right_m,
                0.1 * (1.0 + 0.2 / expected.radius_m),
                kHandDerivedTolerance);
    EXPECT_EQ(estimate.corrected.counts_per_rev, 1000.0);
  }
}

TEST(EstimateClosedForm, UmbmarkDiametersMatchHandDerivedLiterals) {
  // D_L = 0.1 (1 - 0.2 sin(0.005)) = 0.0999000004166662,
  // D_R = 0.1 (1 + 0.2 sin(0.005)) = 0.100099999583334,
  // b = 0.4 x 1.00319326333472 = 0.401277305333890.
  ClosedFormEstimate estimate;
  std::string error;
  ASSERT_TRUE(EstimateClosedForm(ClosedFormMethod::kUmbmark,
                                 HandErrors(),
                                 kHandSide_m,
                                 HandRobot(),
                                 &estimate,
                                 &error));
  EXPECT_NEAR(estimate.corrected.wheel_diameter_left_m,
              0.0999000004166662,
              kHandDerivedTolerance);
  EXPECT_NEAR(estimate.corrected.wheel_diameter_right_m,
              0.100099999583334,
              kHandDerivedTolerance);
  EXPECT_NEAR(
      estimate.corrected.wheelbase_m, 0.401277305333890, kHandDerivedTolerance);
}

TEST(EstimateClosedForm, ZeroBetaGivesExactlyEqualWheels) {
  // x_cw = x_ccw: beta_x = 0 exactly; alpha = (-0.04 - 0.04)/-8 = 0.01.
  ReturnErrors errors = HandErrors();
  errors.x_cw_m = -0.04;
  errors.x_ccw_m = -0.04;
  ClosedFormEstimate estimate;
  std::string error;
  ASSERT_TRUE(EstimateClosedForm(ClosedFormMethod::kUmbmark,
                                 errors,
                                 kHandSide_m,
                                 HandRobot(),
                                 &estimate,
                                 &error));
  EXPECT_EQ(estimate.beta_rad, 0.0);
  EXPECT_EQ(estimate.e_d, 1.0);
  EXPECT_TRUE(std::isinf(estimate.radius_m));
  EXPECT_EQ(estimate.corrected.wheel_diameter_left_m, 0.1);
  EXPECT_EQ(estimate.corrected.wheel_diameter_right_m, 0.1);
  EXPECT_NEAR(estimate.e_b, 1.00640698586249, kHandDerivedTolerance);
  // The coupled term vanishes with beta: same E_b.
  ASSERT_TRUE(EstimateClosedForm(ClosedFormMethod::kCoupled,
                                 errors,
                                 kHandSide_m,
                                 HandRobot(),
                                 &estimate,
                                 &error));
  EXPECT_EQ(estimate.e_d, 1.0);
  EXPECT_NEAR(estimate.e_b, 1.00640698586249, kHandDerivedTolerance);
}

TEST(EstimateClosedForm, AllZeroReturnErrorsGiveTheNominalRobot) {
  ReturnErrors errors;
  errors.num_cw = 2;
  errors.num_ccw = 3;
  for (ClosedFormMethod method : AllClosedFormMethods()) {
    ClosedFormEstimate estimate;
    std::string error;
    ASSERT_TRUE(EstimateClosedForm(
        method, errors, 4.0, HandRobot(), &estimate, &error));
    EXPECT_EQ(estimate.e_b, 1.0) << ClosedFormMethodName(method);
    EXPECT_EQ(estimate.e_d, 1.0) << ClosedFormMethodName(method);
    EXPECT_EQ(estimate.corrected.wheelbase_m, 0.4);
  }
}

// Degenerate input: false with a message, and the output is not touched (so
// no NaN can leak out).
void ExpectFailure(ClosedFormMethod method,
                   const ReturnErrors& errors,
                   double side_m,
                   const std::string& message_part) {
  ClosedFormEstimate estimate;
  estimate.e_b = 7.0;
  std::string error;
  EXPECT_FALSE(EstimateClosedForm(
      method, errors, side_m, HandRobot(), &estimate, &error))
      << ClosedFormMethodName(method);
  EXPECT_NE(error.find(message_part), std::string::npos) << error;
  EXPECT_EQ(estimate.e_b, 7.0);
}

// Valid return errors that admit no estimate: true, usable = false with the
// reason, E_b = E_d = 1 and the nominal robot (no NaN leaks out).
void ExpectUnusable(ClosedFormMethod method,
                    const ReturnErrors& errors,
                    double side_m,
                    const std::string& reason_part) {
  ClosedFormEstimate estimate;
  std::string error;
  ASSERT_TRUE(EstimateClosedForm(
      method, errors, side_m, HandRobot(), &estimate, &error))
      << ClosedFormMethodName(method) << ": " << error;
  EXPECT_FALSE(estimate.usable) << ClosedFormMethodName(method);
  EXPECT_NE(estimate.reason.find(reason_part), std::string::npos)
      << estimate.reason;
  EXPECT_EQ(estimate.e_b, 1.0);
  EXPECT_EQ(estimate.e_d, 1.0);
  EXPECT_EQ(estimate.corrected.wheelbase_m, HandRobot().wheelbase_m);
}

TEST(EstimateClosedForm, RejectsMissingDirections) {
  for (ClosedFormMethod method : AllClosedFormMethods()) {
    ReturnErrors errors = HandErrors();
    errors.num_cw = 0;
    ExpectFailure(method, errors, kHandSide_m, "no CW runs");
    errors = HandErrors();
    errors.num_ccw = 0;
    ExpectFailure(method, errors, kHandSide_m, "no CCW runs");
  }
}

TEST(EstimateClosedForm, AlphaOfAQuarterTurnOrMoreIsNotUsable) {
  // x form: alpha = (x_cw + x_ccw)/-8 = pi/2 exactly needs x_cw + x_ccw = -4
  // pi; take -7 and -7: alpha = 1.75 > pi/2, beta = 0.
  ReturnErrors errors = HandErrors();
  errors.x_cw_m = -7.0;
  errors.x_ccw_m = -7.0;
  ExpectUnusable(ClosedFormMethod::kUmbmark, errors, kHandSide_m, "pi/2");
  ExpectUnusable(ClosedFormMethod::kCoupled, errors, kHandSide_m, "pi/2");
  // Negative side: alpha = -1.75.
  errors.x_cw_m = 7.0;
  errors.x_ccw_m = 7.0;
  ExpectUnusable(ClosedFormMethod::kUmbmark, errors, kHandSide_m, "pi/2");
}

TEST(EstimateClosedForm, CurvatureRadiusInsideTheWheelbaseIsNotUsable) {
  // beta = (x_cw - x_ccw)/-8; x_cw = -4, x_ccw = 4: beta = 1 rad, alpha = 0.
  // R = 1/sin(0.5) = 2.09 m > b/2: fine. With L = 0.2 m, x_cw = -0.4,
  // x_ccw = 0.4: beta = 0.8/0.8 = 1 rad, R = 0.1/sin(0.5) = 0.2086 m > 0.2 m;
  // x_cw = -0.5, x_ccw = 0.5: beta = 1.25 rad, R = 0.1/sin(0.625) = 0.171 m
  // <= b/2 = 0.2 m: no positive E_d.
  ReturnErrors errors = HandErrors();
  errors.x_cw_m = -0.5;
  errors.x_ccw_m = 0.5;
  // y form: beta = (y_cw + y_ccw)/-0.8 = 1.25 rad too, alpha = 0.
  errors.y_cw_m = -0.5;
  errors.y_ccw_m = -0.5;
  ExpectUnusable(ClosedFormMethod::kUmbmark, errors, 0.2, "b/2");
  ExpectUnusable(ClosedFormMethod::kUmbmarkXy, errors, 0.2, "b/2");
  errors.x_cw_m = 0.5;
  errors.x_ccw_m = -0.5;  // beta = -1.25: R = -0.171 m, |R| <= b/2.
  ExpectUnusable(ClosedFormMethod::kUmbmark, errors, 0.2, "b/2");
  errors.x_cw_m = -0.4;
  errors.x_ccw_m = 0.4;
  ClosedFormEstimate estimate;
  std::string error;
  EXPECT_TRUE(EstimateClosedForm(
      ClosedFormMethod::kUmbmark, errors, 0.2, HandRobot(), &estimate, &error))
      << error;
  EXPECT_TRUE(estimate.usable) << estimate.reason;
  // E_d = (0.20857 + 0.2)/(0.20857 - 0.2) = 47.7 (absurd but defined).
  EXPECT_NEAR(estimate.e_d,
              (0.1 / std::sin(0.5) + 0.2) / (0.1 / std::sin(0.5) - 0.2),
              1e-9);
}

TEST(EstimateClosedForm, RejectsNonFiniteInputAndBadSide) {
  ReturnErrors errors = HandErrors();
  errors.y_cw_m = std::nan("");
  ExpectFailure(ClosedFormMethod::kUmbmarkY, errors, kHandSide_m, "not finite");
  errors = HandErrors();
  errors.x_ccw_m = HUGE_VAL;
  ExpectFailure(ClosedFormMethod::kCoupled, errors, kHandSide_m, "not finite");
  ExpectFailure(ClosedFormMethod::kUmbmark, HandErrors(), 0.0, "side_m");
  ExpectFailure(ClosedFormMethod::kUmbmark, HandErrors(), -1.0, "side_m");
  ExpectFailure(
      ClosedFormMethod::kUmbmark, HandErrors(), std::nan(""), "side_m");
}

TEST(ClosedFormMethodName, NamesRoundTrip) {
  const std::vector<std::string> names = {"umbmark",
                                          "umbmark_y",
                                          "umbmark_xy",
                                          "coupled",
                                          "coupled_y",
                                          "coupled_xy"};
  const std::vector<ClosedFormMethod> methods = AllClosedFormMethods();
  ASSERT_EQ(methods.size(), names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(ClosedFormMethodName(methods[i]), names[i]);
    ClosedFormMethod parsed;
    ASSERT_TRUE(ParseClosedFormMethod(names[i], &parsed));
    EXPECT_EQ(parsed, methods[i]);
  }
  ClosedFormMethod parsed;
  EXPECT_FALSE(ParseClosedFormMethod("refined", &parsed));
  EXPECT_FALSE(ParseClosedFormMethod("UMBmark", &parsed));
}

// ---- Return errors ---------------------------------------------------------

// A robot whose counts are exactly 1 mm of arc: pi D / cpr = pi 0.1 /
// (100 pi) = 0.001 m.
RobotParams MillimetreRobot() {
  RobotParams robot = PaperRobot();
  robot.wheel_diameter_left_m = 0.1;
  robot.wheel_diameter_right_m = 0.1;
  robot.wheelbase_m = 0.4;
  robot.counts_per_rev = 100.0 * M_PI;
  return robot;
}

DatasetRun StraightRun(const std::string& id,
                       Direction direction,
                       double end_x_m,
                       double end_y_m) {
  DatasetRun run;
  run.id = id;
  run.direction = direction;
  // 2000 counts on both wheels: a 2 m straight along +x.
  run.encoders = {{0.0, 0, 0}, {1.0, 1000, 1000}, {2.0, 2000, 2000}};
  run.has_end = true;
  run.end = {end_x_m, end_y_m, 0.0};
  return run;
}

TEST(ComputeReturnErrors, IsMeasuredMinusNominalOdometryAveragedPerDirection) {
  Dataset dataset;
  dataset.robot = MillimetreRobot();
  dataset.side_m = 2.0;
  // Odometry ends at (2, 0) for every run. eps: cw-1 (0.01, -0.03),
  // cw-2 (0.03, -0.01) -> centre (0.02, -0.02); ccw-1 (-0.05, 0.04) alone.
  dataset.runs = {StraightRun("cw-1", Direction::kCw, 2.01, -0.03),
                  StraightRun("ccw-1", Direction::kCcw, 1.95, 0.04),
                  StraightRun("cw-2", Direction::kCw, 2.03, -0.01)};
  DatasetRun trajectory = StraightRun("loop", Direction::kNone, 9.0, 9.0);
  dataset.runs.push_back(trajectory);  // Not a square run: ignored.
  ReturnErrors errors;
  std::string error;
  ASSERT_TRUE(ComputeReturnErrors(dataset, &errors, &error)) << error;
  // A 2 m straight integrated from integers: exact to ~1e-15 m.
  constexpr double kTolerance_m = 1e-12;
  EXPECT_EQ(errors.num_cw, 2);
  EXPECT_EQ(errors.num_ccw, 1);
  ASSERT_EQ(errors.runs.size(), 3u);
  EXPECT_EQ(errors.runs[1].id, "ccw-1");
  EXPECT_EQ(errors.runs[1].direction, Direction::kCcw);
  EXPECT_NEAR(errors.runs[1].x_m, -0.05, kTolerance_m);
  EXPECT_NEAR(errors.runs[1].y_m, 0.04, kTolerance_m);
  EXPECT_NEAR(errors.x_cw_m, 0.02, kTolerance_m);
  EXPECT_NEAR(errors.y_cw_m, -0.02, kTolerance_m);
  EXPECT_NEAR(errors.x_ccw_m, -0.05, kTolerance_m);
  EXPECT_NEAR(errors.y_ccw_m, 0.04, kTolerance_m);
}

TEST(ComputeReturnErrors, RejectsMissingEndsAndMissingDirections) {
  Dataset dataset;
  dataset.robot = MillimetreRobot();
  dataset.runs = {StraightRun("cw-1", Direction::kCw, 2.0, 0.0)};
  ReturnErrors errors;
  std::string error;
  EXPECT_FALSE(ComputeReturnErrors(dataset, &errors, &error));
  EXPECT_NE(error.find("no CCW runs"), std::string::npos) << error;
  dataset.runs = {StraightRun("ccw-1", Direction::kCcw, 2.0, 0.0)};
  EXPECT_FALSE(ComputeReturnErrors(dataset, &errors, &error));
  EXPECT_NE(error.find("no CW runs"), std::string::npos) << error;
  dataset.runs = {StraightRun("cw-1", Direction::kCw, 2.0, 0.0),
                  StraightRun("ccw-1", Direction::kCcw, 2.0, 0.0)};
  dataset.runs[1].has_end = false;
  EXPECT_FALSE(ComputeReturnErrors(dataset, &errors, &error));
  EXPECT_NE(error.find("ccw-1"), std::string::npos) << error;
}

TEST(ComputeReturnErrors, RunWithoutLogUsesTheCommandedSquare) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.side_m = 1.0;
  options.runs_per_direction = 1;
  options.errors.e_b = 1.02;
  options.errors.e_d = 0.98;
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(SimulateUmbmark(options, &dataset, &error)) << error;
  ReturnErrors with_logs;
  ASSERT_TRUE(ComputeReturnErrors(dataset, &with_logs, &error)) << error;
  // The simulator's logs are the commanded counts: dropping them must not
  // change anything.
  for (DatasetRun& run : dataset.runs) run.encoders.clear();
  ReturnErrors without_logs;
  ASSERT_TRUE(ComputeReturnErrors(dataset, &without_logs, &error)) << error;
  EXPECT_EQ(with_logs.x_cw_m, without_logs.x_cw_m);
  EXPECT_EQ(with_logs.y_ccw_m, without_logs.y_ccw_m);
  EXPECT_NE(with_logs.x_cw_m, 0.0);
}

// ---- Round trips on simulated data (CONVENTIONS §8) ------------------------

struct TrueAngles {
  double alpha_rad;  // Under-turn per commanded 90-degree turn.
  double beta_rad;   // Heading change over one commanded straight.
};

// The true alpha and beta of the avg-model robot (independent of the closed
// forms' inverse): the controller turns 90 degrees with b_n, so the robot
// turns (pi/2)/E_b and under-turns alpha = (pi/2)(1 - 1/E_b). On a straight
// each wheel rolls L D_w/D_a, so the heading changes by
// L (D_R - D_L)/(D_a b) = 2 L (E_d - 1)/((E_d + 1) E_b b_n).
TrueAngles TrueAnglesOf(double e_b,
                        double e_d,
                        double side_m,
                        double wheelbase_m) {
  return {0.5 * M_PI * (1.0 - 1.0 / e_b),
          2.0 * side_m * (e_d - 1.0) / ((e_d + 1.0) * e_b * wheelbase_m)};
}

struct RoundTripCase {
  double side_m;
  double e_b;
  double e_d;
};

// Small errors at the paper's robot, short to long tracks.
const RoundTripCase kRoundTripCases[] = {
    {0.2, 0.99, 0.99},
    {1.0, 1.01, 1.005},
    {2.0, 0.995, 1.01},
    {4.0, 0.99, 0.99},
    {4.0, 1.005, 0.995},
};

// Noise-free simulated return errors of the paper's robot.
void SimulateErrors(const RoundTripCase& c, ReturnErrors* errors) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.side_m = c.side_m;
  options.errors.e_b = c.e_b;
  options.errors.e_d = c.e_d;
  options.runs_per_direction = 1;  // Noise-free: one run is all runs.
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(SimulateUmbmark(options, &dataset, &error)) << error;
  ASSERT_TRUE(ComputeReturnErrors(dataset, errors, &error)) << error;
}

// CONVENTIONS §8 gives the second-order bias of each form's alpha under the
// avg model without noise:
//   x form:  alpha - alpha^2 - 1.5 beta^2
//   y form:  alpha + 2 alpha^2 + 2.5 beta^2
//   mean:    alpha + 0.5 alpha^2 + 0.5 beta^2
// and the coupled term adds pi b_n (x_cw - x_ccw)/(16 L^2) = -(pi b_n/4L)
// beta_x (first order). Neglected are the third-order terms and, in the x
// form, a term -(E_d - 1)^2 / 2 independent of L (in-place turns with unequal
// wheels also move the robot; since E_d - 1 ~ beta b_n / L it rivals
// 1.5 beta^2 on small squares). We allow c_form (order^3 + (E_d - 1)^2),
// order = |alpha| + |beta|, with c_form about twice the largest ratio
// |alpha_form - formula| / (order^3 + (E_d - 1)^2) measured by the
// independent tests/independent/closed_form_remainder.py over L in
// {0.2 ... 4} m, E_b, E_d in {0.99, 0.995, 1.005, 1.01} (this test's
// cases are on that grid): x 1.195, y 0.517, mean 0.839. (Against order^3
// alone the x form's ratio reaches 24 at L = 0.2 m: the turn term.)
constexpr double kXFormRemainderFactor = 2.5;
constexpr double kYFormRemainderFactor = 1.0;
constexpr double kXyFormRemainderFactor = 1.7;
// beta is right to first order; the same script measures |beta_form - beta|
// up to 1.13 order^2 (y form; x 1.07, mean 0.30): we allow 2 order^2.
constexpr double kSecondOrderFactor = 2.0;

TEST(EstimateClosedForm, RoundTripsFollowTheSecondOrderBiasOfEachForm) {
  const RobotParams nominal = PaperRobot();  // The paper's robot.
  const double b_n = nominal.wheelbase_m;
  for (const RoundTripCase& c : kRoundTripCases) {
    SCOPED_TRACE("L = " + std::to_string(c.side_m) + ", E_b = " +
                 std::to_string(c.e_b) + ", E_d = " + std::to_string(c.e_d));
    ReturnErrors errors;
    ASSERT_NO_FATAL_FAILURE(SimulateErrors(c, &errors));
    const TrueAngles truth = TrueAnglesOf(c.e_b, c.e_d, c.side_m, b_n);
    const double a = truth.alpha_rad, be = truth.beta_rad;
    const double order = std::abs(a) + std::abs(be);
    const double neglected =
        order * order * order + (c.e_d - 1.0) * (c.e_d - 1.0);
    const double second = kSecondOrderFactor * order * order;
    const double coupled_shift = -M_PI * b_n / (4.0 * c.side_m) * be;
    // The coupled shift uses the estimated beta_x (second-order error): the
    // script measures the coupled remainder at most 0.91 (neglected +
    // (pi b_n/4L) order^2), below this sum of the x form's and that term.
    const double coupled_tol = kXFormRemainderFactor * neglected +
                               M_PI * b_n / (4.0 * c.side_m) * second;
    const struct {
      ClosedFormMethod method;
      double expected_alpha_rad;
      double tolerance_rad;
    } expectations[] = {
        {ClosedFormMethod::kUmbmark,
         a - a * a - 1.5 * be * be,
         kXFormRemainderFactor * neglected},
        {ClosedFormMethod::kUmbmarkY,
         a + 2 * a * a + 2.5 * be * be,
         kYFormRemainderFactor * neglected},
        {ClosedFormMethod::kUmbmarkXy,
         a + 0.5 * a * a + 0.5 * be * be,
         kXyFormRemainderFactor * neglected},
        {ClosedFormMethod::kCoupled,
         a - a * a - 1.5 * be * be + coupled_shift,
         coupled_tol},
    };
    for (const auto& expected : expectations) {
      SCOPED_TRACE(ClosedFormMethodName(expected.method));
      ClosedFormEstimate estimate;
      std::string error;
      ASSERT_TRUE(EstimateClosedForm(
          expected.method, errors, c.side_m, nominal, &estimate, &error))
          << error;
      EXPECT_NEAR(estimate.alpha_rad,
                  expected.expected_alpha_rad,
                  expected.tolerance_rad);
      EXPECT_NEAR(estimate.beta_rad, be, second);
      // E_b follows alpha exactly: the inverse of alpha = (pi/2)(1 - 1/E_b).
      EXPECT_NEAR(estimate.e_b,
                  (0.5 * M_PI) / (0.5 * M_PI - expected.expected_alpha_rad),
                  2.0 * expected.tolerance_rad);
      EXPECT_NEAR(estimate.corrected.wheelbase_m, estimate.e_b * b_n, 1e-15);
    }
  }
}

TEST(EstimateClosedForm, XyMeanIsMoreAccurateThanEitherFormWithoutNoise) {
  // The mean cancels most of the second-order bias (CONVENTIONS §8).
  const RobotParams nominal = PaperRobot();
  ReturnErrors errors;
  ASSERT_NO_FATAL_FAILURE(SimulateErrors({4.0, 0.99, 0.99}, &errors));
  std::string error;
  ClosedFormEstimate x, y, xy;
  ASSERT_TRUE(EstimateClosedForm(
      ClosedFormMethod::kUmbmark, errors, 4.0, nominal, &x, &error));
  ASSERT_TRUE(EstimateClosedForm(
      ClosedFormMethod::kUmbmarkY, errors, 4.0, nominal, &y, &error));
  ASSERT_TRUE(EstimateClosedForm(
      ClosedFormMethod::kUmbmarkXy, errors, 4.0, nominal, &xy, &error));
  EXPECT_LT(std::abs(xy.e_b - 0.99), std::abs(x.e_b - 0.99));
  EXPECT_LT(std::abs(xy.e_b - 0.99), std::abs(y.e_b - 0.99));
}

TEST(EstimateClosedForm, CoupledXIsLessAccurateThanUmbmarkXOnASmallAvgSquare) {
  // CONVENTIONS §8, measured with an independent implementation: avg model,
  // L = 0.2 m, E_b = E_d = 0.99, no noise: |E_b error| 5.1e-3 for coupled x
  // and 2.1e-4 for UMBmark x. The figures are quoted to two significant
  // digits, so each must lie within half a unit of the last digit.
  const RobotParams nominal = PaperRobot();
  ReturnErrors errors;
  ASSERT_NO_FATAL_FAILURE(SimulateErrors({0.2, 0.99, 0.99}, &errors));
  std::string error;
  ClosedFormEstimate umbmark, coupled;
  ASSERT_TRUE(EstimateClosedForm(
      ClosedFormMethod::kUmbmark, errors, 0.2, nominal, &umbmark, &error));
  ASSERT_TRUE(EstimateClosedForm(
      ClosedFormMethod::kCoupled, errors, 0.2, nominal, &coupled, &error));
  const double umbmark_error = std::abs(umbmark.e_b - 0.99);
  const double coupled_error = std::abs(coupled.e_b - 0.99);
  EXPECT_LT(umbmark_error, coupled_error);
  EXPECT_NEAR(coupled_error, 5.1e-3, 0.05e-3);
  EXPECT_NEAR(umbmark_error, 2.1e-4, 0.05e-4);
}

TEST(EstimateClosedForm, CoupledXRecoversEbOnASmallSquareUnderTheRightModel) {
  // CONVENTIONS §8: under the "right" model (D_R nominal) the coupled term
  // recovers E_b to ~1e-4 at small L while UMBmark is off by ~5e-3.
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.side_m = 0.2;
  options.runs_per_direction = 1;
  options.errors.e_b = 0.99;
  options.errors.e_d = 0.99;
  options.diameter_model = DiameterModel::kRight;
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(SimulateUmbmark(options, &dataset, &error)) << error;
  ReturnErrors errors;
  ASSERT_TRUE(ComputeReturnErrors(dataset, &errors, &error)) << error;
  ClosedFormEstimate umbmark, coupled;
  ASSERT_TRUE(EstimateClosedForm(ClosedFormMethod::kUmbmark,
                                 errors,
                                 0.2,
                                 dataset.robot,
                                 &umbmark,
                                 &error));
  ASSERT_TRUE(EstimateClosedForm(ClosedFormMethod::kCoupled,
                                 errors,
                                 0.2,
                                 dataset.robot,
                                 &coupled,
                                 &error));
  // "~1e-4" and "~5e-3": order-of-magnitude figures; we check the order.
  EXPECT_LT(std::abs(coupled.e_b - 0.99), 5e-4);
  EXPECT_GT(std::abs(umbmark.e_b - 0.99), 2.5e-3);
  EXPECT_LT(std::abs(umbmark.e_b - 0.99), 1e-2);
}

// The runs' arcs made once (MakeRunArcs) give the return errors of
// ComputeReturnErrors to the bit, before and after a correction, for logged
// and commanded (logless) runs, and the same error for a run without an end.
TEST(RunArcs, ReturnErrorsEqualThoseFromTheSamples) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.errors = {0.99, 1.01, 1.0};
  options.runs_per_direction = 2;
  options.endpoint_std_m = 0.01;
  Dataset dataset;
  ASSERT_TRUE(SimulateUmbmark(options, &dataset, nullptr));
  dataset.runs[1].encoders.clear();  // Drove the commanded square.
  for (size_t i = 1; i < dataset.runs[2].encoders.size(); ++i) {
    dataset.runs[2].encoders[i].left_ticks += int64_t(i % 3) - 1;
  }
  const internal::RunArcs arcs = internal::MakeRunArcs(dataset);
  RobotParams corrected = dataset.robot;
  corrected.wheelbase_m *= 0.99;
  for (const RobotParams& robot : {dataset.robot, corrected}) {
    ReturnErrors from_samples, from_arcs;
    ASSERT_TRUE(ComputeReturnErrors(dataset, robot, &from_samples, nullptr));
    ASSERT_TRUE(internal::ComputeReturnErrors(
        dataset, &arcs, robot, &from_arcs, nullptr));
    ASSERT_EQ(from_arcs.runs.size(), from_samples.runs.size());
    for (size_t i = 0; i < from_arcs.runs.size(); ++i) {
      EXPECT_EQ(from_arcs.runs[i].x_m, from_samples.runs[i].x_m) << i;
      EXPECT_EQ(from_arcs.runs[i].y_m, from_samples.runs[i].y_m) << i;
    }
    EXPECT_EQ(from_arcs.x_cw_m, from_samples.x_cw_m);
    EXPECT_EQ(from_arcs.y_ccw_m, from_samples.y_ccw_m);
  }
  dataset.runs[3].has_end = false;
  const internal::RunArcs without_end = internal::MakeRunArcs(dataset);
  ReturnErrors unused;
  std::string from_samples, from_arcs;
  EXPECT_FALSE(ComputeReturnErrors(dataset, &unused, &from_samples));
  EXPECT_FALSE(internal::ComputeReturnErrors(
      dataset, &without_end, dataset.robot, &unused, &from_arcs));
  EXPECT_EQ(from_arcs, from_samples);
  EXPECT_NE(from_arcs.find("no measured end pose"), std::string::npos);
}

}  // namespace
}  // namespace odocal
