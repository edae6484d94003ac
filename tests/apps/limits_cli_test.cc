// Bounded resources and no signal (issue 12.1): every count and size flag
// has an upper bound checked as a usage error before any allocation, and a
// command never dies of a signal.
#include <string>

#include "gtest/gtest.h"
#include "test_util/cli.h"

namespace odocal::testing {
namespace {

const std::string kDataset =
    ShellQuote(std::string(ODOCAL_DATASETS_DIR) + "/sim-noisy-2m");

// The shell reports 128 + N when signal N ended the command (and RunOdocal
// 128 when the shell itself was signalled).
constexpr int kSignalled = 128;

TEST(Limits, CountAndSizeFlagsBeyondTheirBoundAreUsageErrors) {
  const std::string out = ShellQuote(MakeTempDir("limits") + "/data");
  for (const std::string& args :
       {std::string("design-track --sides_m=300000"),
        std::string("design-track --jobs=2000"),
        std::string("design-track --jobs=257"),
        std::string("design-track --runs_per_direction=2000000000"),
        std::string("design-track --trials=2147483647"),
        // 1e6 trials (allowed) x 11 sides: beyond the product bound; as int
        // the product overflows.
        std::string("design-track --trials=1000000 --sides_m=1,2,3,4,5,6,7,8,"
                    "9,10,11"),
        "design-track --sides_m=" +
            [] {
              std::string sides = "1";
              for (int i = 2; i <= 101; ++i) sides += "," + std::to_string(i);
              return sides;
            }(),
        std::string("design-track --trials=0"),
        "simulate --out=" + out + " --runs_per_direction=100000000",
        "simulate --out=" + out + " --side_m=1e9",
        "calibrate " + kDataset + " --max_iterations=1000000000",
        "batch --jobs=2000 --jsonl=- " + kDataset}) {
    const CliResult result = RunOdocal(args);
    EXPECT_EQ(result.exit_code, 2) << args << "\n" << result.err;
    EXPECT_EQ(result.err.rfind("odocal: --", 0), 0u) << args << "\n"
                                                     << result.err;
  }
  EXPECT_FALSE(FileExists(MakeTempDir("unused") + "/data"));
}

TEST(Limits, HostileRefinementBoundsEndWithAnExitCodeNotASignal) {
  for (const std::string& flags : {std::string("--e_b_min=1e-200"),
                                   std::string("--e_d_min=1e-300"),
                                   std::string("--e_b_max=1e300")}) {
    const CliResult result = RunOdocal("calibrate " + kDataset + " " + flags);
    EXPECT_LT(result.exit_code, kSignalled) << flags << "\n" << result.err;
    EXPECT_TRUE(result.exit_code == 0 || result.exit_code == 2 ||
                result.exit_code == 4)
        << flags << " " << result.exit_code << "\n"
        << result.err;
  }
}

}  // namespace
}  // namespace odocal::testing
