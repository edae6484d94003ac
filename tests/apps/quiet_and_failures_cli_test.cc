// Issue 12: Ceres' and glog's own output stays off stderr unless --v, and
// design-track exits 4 when no method succeeded at any side.
#include <string>

#include "gtest/gtest.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using testing::CliResult;
using testing::RunOdocal;

// --e_b_min=1e-200 makes Ceres fail to evaluate residual blocks; it logs a
// multi-line warning for each, which must not reach the user's stderr: only
// odocal's own lines, each starting with "odocal: ".
TEST(QuietCli, CeresAndGlogStayOffStderrUnlessVerbose) {
  const CliResult quiet =
      RunOdocal("calibrate " + std::string(ODOCAL_DATASETS_DIR) +
                "/sim-noisy-2m --methods=refined --e_b_min=1e-200");
  EXPECT_EQ(quiet.exit_code, 4) << quiet.err;
  size_t begin = 0;
  while (begin < quiet.err.size()) {
    const size_t end = quiet.err.find('\n', begin);
    const std::string line = quiet.err.substr(begin, end - begin);
    EXPECT_EQ(line.rfind("odocal: ", 0), 0u) << "not odocal's: " << line;
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  const CliResult verbose =
      RunOdocal("calibrate " + std::string(ODOCAL_DATASETS_DIR) +
                "/sim-noisy-2m --methods=refined --e_b_min=1e-200 --v=1");
  EXPECT_NE(verbose.err.find("residual_block"), std::string::npos);
}

// An end-point std of 1000 m per metre of side: every closed-form trial's
// |alpha| exceeds pi/2, so umbmark fails everywhere.
TEST(QuietCli, DesignTrackExits4WhenNoMethodSucceededAnywhere) {
  const CliResult result = RunOdocal(
      "design-track --sides_m=4 --trials=3 --methods=umbmark "
      "--noise=linear:1000");
  EXPECT_EQ(result.exit_code, 4) << result.err;
  EXPECT_NE(result.err.find("no method succeeded at any side"),
            std::string::npos)
      << result.err;
}

}  // namespace
}  // namespace odocal
