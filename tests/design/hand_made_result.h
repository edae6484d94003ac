// A small DesignResult written by hand (one side, a method with stats and
// one that failed in every trial) for the output tests of design/.
#ifndef ODOCAL_TESTS_DESIGN_HAND_MADE_RESULT_H_
#define ODOCAL_TESTS_DESIGN_HAND_MADE_RESULT_H_

#include "odocal/track_design.h"

namespace odocal::testing {

// trials 4, validation side 4 m, uncalibrated CW 0.5 m / CCW 0.25 m; side
// 2 m (std 0.122 m, CRLB 1e-3 / 2e-3): umbmark with RMSE 0.01 / 0.02, bias
// -0.001 / 0.002, validation 0.3 (CW 0.2, CCW 0.4) m and 1 failure; refined
// failed in all 4 trials. umbmark is recommended at 2 m.
inline DesignResult HandMadeResult() {
  DesignResult result;
  result.trials = 4;
  result.validation_side_m = 4.0;
  result.methods = {"umbmark", "refined"};
  result.uncalibrated = {0.5, 0.25};
  SideResult side;
  side.side_m = 2.0;
  side.endpoint_std_m = 0.122;
  side.crlb.e_b_std = 1e-3;
  side.crlb.e_d_std = 2e-3;
  MethodStats umbmark;
  umbmark.method = "umbmark";
  umbmark.e_b_rmse = 0.01;
  umbmark.e_d_rmse = 0.02;
  umbmark.e_b_bias = -0.001;
  umbmark.e_d_bias = 0.002;
  umbmark.validation_error_m = 0.3;
  umbmark.validation_error_cw_m = 0.2;
  umbmark.validation_error_ccw_m = 0.4;
  umbmark.failures = 1;
  umbmark.first_failure = "umbmark: degenerate";
  MethodStats refined;
  refined.method = "refined";
  refined.failures = 4;  // Every trial: no statistics.
  refined.first_failure = "refined: no convergence";
  side.methods = {umbmark, refined};
  result.sides = {side};
  result.recommended = {{"umbmark", 2.0}};
  return result;
}

}  // namespace odocal::testing

#endif  // ODOCAL_TESTS_DESIGN_HAND_MADE_RESULT_H_
