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

TEST(FormatResultTable, NamesFromTheDatasetCannotDriveTheTerminal) {
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(
      SimulateSquare(2.0, 0.99, 1.01), CalibrationOptions(), &result, &error));
  // A clear-screen, a title change, a line break and an 8-bit CSI.
  result.dataset_name = "x\x1b[2J\x1b]0;pwned\x07\nfake row\x9b";
  result.dataset_format = "odocal/1\r";
  result.estimates[0].usable = false;
  result.estimates[0].reason = "run cw-\x1b[31m01: no end";
  const std::string table = FormatResultTable(result);
  for (char c = 0; c < 0x20; ++c) {
    if (c == '\n') continue;
    EXPECT_EQ(table.find(c), std::string::npos) << int(c);
  }
  EXPECT_EQ(table.find('\x7f'), std::string::npos);
  EXPECT_EQ(table.find("\nfake row"), std::string::npos) << table;
  EXPECT_NE(
      table.find("dataset x\\x1b[2J\\x1b]0;pwned\\x07\\x0afake row\xef\xbf\xbd"
                 " (odocal/1\\x0d)"),
      std::string::npos)
      << table;
  EXPECT_NE(table.find("failed: run cw-\\x1b[31m01: no end"), std::string::npos)
      << table;
}

}  // namespace
}  // namespace odocal
