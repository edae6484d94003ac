#include "odocal/refine/covariance.h"

#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

TEST(UsabilityReason, NamesTheActiveBound) {
  Minimum best;
  best.termination = ceres::CONVERGENCE;
  best.params[kWheelbaseRatio] = ParameterBox().e_b_max;
  const std::string reason =
      UsabilityReason(best, ParameterBox(), false, false, 10, "");
  EXPECT_NE(reason.find("E_b = 1.25"), std::string::npos) << reason;
  best.params[kWheelbaseRatio] = 1.0;
  EXPECT_EQ(UsabilityReason(best, ParameterBox(), false, false, 10, ""), "");
  best.termination = ceres::NO_CONVERGENCE;
  EXPECT_NE(UsabilityReason(best, ParameterBox(), false, false, 10, "")
                .find("did not converge"),
            std::string::npos);
}

TEST(FindRunnerUp, TwoMinimaOfEqualCostFarApartAreAmbiguous) {
  RefinementResult out;
  out.usable = true;
  out.sigma2 = 1.0;
  out.covariance = 1e-6 * Eigen::MatrixXd::Identity(2, 2);
  std::vector<Minimum> distinct(2);
  distinct[0].cost = 10.0;
  distinct[1].cost = 10.5;                    // chi2 = 1 < 5.991.
  distinct[1].params[kWheelbaseRatio] = 1.1;  // 100 std away.
  FindRunnerUp(distinct, 2, &out);
  EXPECT_TRUE(out.has_runner_up);
  EXPECT_TRUE(out.ambiguous);
  EXPECT_EQ(out.runner_up.e_b, 1.1);
}

}  // namespace
}  // namespace odocal::internal
