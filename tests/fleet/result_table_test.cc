#include <string>

#include "fleet/simulated_dataset.h"
#include "gtest/gtest.h"
#include "odocal/calibration.h"

namespace odocal {
namespace {

using testing::ClosedFormMethods;
using testing::DefaultMethods;
using testing::SimulateSquare;

TEST(FormatResultTable, ListsEveryMethodAndTheTruth) {
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(
      SimulateSquare(2.0, 0.99, 1.01), CalibrationOptions(), &result, &error));
  const std::string table = FormatResultTable(result);
  for (const std::string& method : ClosedFormMethods()) {
    EXPECT_NE(table.find("\n" + method + " "), std::string::npos) << table;
  }
  EXPECT_NE(table.find("\ntruth "), std::string::npos) << table;
  EXPECT_NE(table.find("E_b-truth"), std::string::npos) << table;
  EXPECT_NE(table.find("E_max,syst before correction"), std::string::npos);
  // The truth row carries the true wheelbase 0.99 x 0.385 = 0.38115 m.
  EXPECT_NE(table.find("0.3811500"), std::string::npos) << table;
}

}  // namespace
}  // namespace odocal
