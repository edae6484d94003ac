// `odocal validate` through the real binary: a calibration from `calibrate
// --json` checked on bundled OptiOdom recordings, against the authors'
// published nominal errors, and the bad-input exits.
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "test_util/cli.h"

namespace odocal::testing {
namespace {

const std::string kOptiOdom = ODOCAL_DATASETS_DIR "/optiodom/";

struct Row {
  std::string dataset;
  int runs = 0;
  double nominal_mean_mm = 0, nominal_max_mm = 0;
  double calibrated_mean_mm = 0, calibrated_max_mm = 0;
};

// The rows of the table after the header line "dataset\truns...".
std::vector<Row> ParseTable(const std::string& out) {
  std::vector<Row> rows;
  std::istringstream in(out);
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.rfind("dataset\t", 0) == 0) {
      header = true;
      continue;
    }
    if (!header) continue;
    std::istringstream cells(line);
    Row row;
    cells >> row.dataset >> row.runs >> row.nominal_mean_mm >>
        row.nominal_max_mm >> row.calibrated_mean_mm >> row.calibrated_max_mm;
    if (cells) rows.push_back(row);
  }
  return rows;
}

std::string WriteText(const std::string& dir,
                      const std::string& name,
                      const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ValidateCli, ReportsNominalAndCalibratedErrorsPerRecording) {
  const std::string dir = MakeTempDir("validate");
  const std::string calibration = dir + "/c.json";
  const CliResult calibrate =
      RunOdocal("calibrate " + ShellQuote(kOptiOdom + "circular/250620202104") +
                " --json=" + ShellQuote(calibration));
  ASSERT_EQ(calibrate.exit_code, 0) << calibrate.err;
  const CliResult cli =
      RunOdocal("validate " + ShellQuote(calibration) + " " +
                ShellQuote(kOptiOdom + "circular/250620202104") + " " +
                ShellQuote(kOptiOdom + "circular/231220200121") + " " +
                ShellQuote(kOptiOdom + "free/020120212354"));
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const std::vector<Row> rows = ParseTable(cli.out);
  ASSERT_EQ(rows.size(), 3u) << cli.out;
  // Nominal max final position errors published by the OptiOdom authors
  // (datasets/optiodom/published-results.csv, max_final_pos_err0_m); the
  // table prints 0.01 mm.
  constexpr double kPrintTolerance_mm = 0.01;
  const struct {
    const char* name;
    int runs;
    double published_mm;
  } expected[] = {{"250620202104", 6, 50.799},
                  {"231220200121", 6, 155.301},
                  {"020120212354", 1, 164.880}};
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].dataset, expected[i].name);
    EXPECT_EQ(rows[i].runs, expected[i].runs);
    EXPECT_NEAR(
        rows[i].nominal_max_mm, expected[i].published_mm, kPrintTolerance_mm)
        << rows[i].dataset;
    EXPECT_LE(rows[i].nominal_mean_mm, rows[i].nominal_max_mm);
    EXPECT_LE(rows[i].calibrated_mean_mm, rows[i].calibrated_max_mm);
  }
  // On the recording it was fitted to, the calibration beats nominal.
  EXPECT_LT(rows[0].calibrated_max_mm, rows[0].nominal_max_mm);
  EXPECT_NE(cli.out.find("(refined)"), std::string::npos) << cli.out;
}

TEST(ValidateCli, ArgumentsAndBadCalibrationsAreRefused) {
  const std::string dataset = ShellQuote(kOptiOdom + "free/020120212354");
  EXPECT_EQ(RunOdocal("validate").exit_code, 2);
  EXPECT_EQ(RunOdocal("validate only-one.json").exit_code, 2);
  EXPECT_EQ(RunOdocal("validate --frobnicate a.json " + dataset).exit_code, 2);
  EXPECT_EQ(RunOdocal("validate --help").exit_code, 0);
  const std::string dir = MakeTempDir("validate-bad");
  const struct {
    const char* text;
    const char* message;
  } cases[] = {
      {"[1, 2", "not a JSON object"},
      {R"({"format": "other"})", "format"},
      {R"({"format": "odocal-result/1"})", "estimates"},
      {R"({"format": "odocal-result/1", "estimates": {}})",
       "estimates.refined"},
      {R"({"format": "odocal-result/1", "estimates": {"refined":
          {"E_b": -1, "E_d": 1}}})",
       "estimates.refined.E_b"},
      {R"({"format": "odocal-result/1", "estimates": {"refined":
          {"E_b": 1, "E_d": "x"}}})",
       "estimates.refined.E_d"},
      // Absurd ratios: no robot's wheelbase is 1e308 times its nominal one,
      // nor its wheels 1e-300 or 100 times each other, nor its scale 0.
      {R"({"format": "odocal-result/1", "estimates": {"refined":
          {"E_b": 1e308, "E_d": 1}}})",
       "estimates.refined.E_b: 1e+308 is outside [0.2, 5]"},
      {R"({"format": "odocal-result/1", "estimates": {"refined":
          {"E_b": 1e400, "E_d": 1}}})",
       "not a JSON object"},  // The parser refuses a number beyond a double.
      {R"({"format": "odocal-result/1", "estimates": {"refined":
          {"E_b": 1, "E_d": 1e-300}}})",
       "estimates.refined.E_d: 1e-300 is outside"},
      {R"({"format": "odocal-result/1", "estimates": {"refined":
          {"E_b": 1, "E_d": 100}}})",
       "estimates.refined.E_d: 100 is outside"},
      {R"({"format": "odocal-result/1", "estimates": {"refined":
          {"E_b": 1, "E_d": 1, "E_s": 0}}})",
       "estimates.refined.E_s: 0 is outside"},
      {R"({"format": "odocal-result/1", "estimates": {"refined":
          {"E_b": 1, "E_d": 1, "E_s": -1.01}}})",
       "estimates.refined.E_s: -1.01 is outside"},
  };
  int k = 0;
  for (const auto& c : cases) {
    const std::string path =
        WriteText(dir, "c" + std::to_string(k++) + ".json", c.text);
    const CliResult cli =
        RunOdocal("validate " + ShellQuote(path) + " " + dataset);
    EXPECT_EQ(cli.exit_code, 3) << c.text;
    EXPECT_NE(cli.err.find(c.message), std::string::npos) << cli.err;
    EXPECT_EQ(cli.out, "") << c.text;
  }
  const CliResult missing =
      RunOdocal("validate " + ShellQuote(dir + "/none.json") + " " + dataset);
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_NE(missing.err.find("cannot open file: no such file"),
            std::string::npos);
  // A good calibration on a dataset that does not load: exit 3, no table.
  const std::string good =
      WriteText(dir,
                "good.json",
                R"({"format": "odocal-result/1", "estimates": {"refined":
          {"E_b": 1.01, "E_d": 1.0, "E_s": null}}})");
  const CliResult bad_dataset =
      RunOdocal("validate " + ShellQuote(good) + " " + dataset + " " +
                ShellQuote(dir + "/no-dataset"));
  EXPECT_EQ(bad_dataset.exit_code, 3);
  EXPECT_EQ(bad_dataset.out, "");
  EXPECT_EQ(RunOdocal("validate " + ShellQuote(good) + " " + dataset +
                      " --method=umbmark_xy")
                .exit_code,
            3);
}

}  // namespace
}  // namespace odocal::testing
