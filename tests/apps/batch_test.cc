// `odocal batch` through the real binary: every line must be what
// `odocal calibrate --json` writes for the same dataset (compacted to one
// line), in input order whatever --jobs; failures are isolated (exit 4).
#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "test_util/cli.h"

namespace odocal::testing {
namespace {

// Removes the white space outside JSON strings: the compact form of a
// pretty-printed JSON text. Written independently of the JSON library that
// `batch` uses, so that the comparison below is byte for byte.
std::string StripJsonWhitespace(const std::string& text) {
  std::string out;
  bool in_string = false, escaped = false;
  for (char c : text) {
    if (in_string) {
      out += c;
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') in_string = true;
    if (c == ' ' || c == '\n' || c == '\t' || c == '\r') continue;
    out += c;
  }
  return out;
}

// The line batch writes for a dataset: calibrate's JSON compacted, with
// "input": the path as given, after "odocal_version" (paths here need no
// JSON escaping).
std::string BatchLine(const std::string& calibrate_json,
                      const std::string& input) {
  std::string line = StripJsonWhitespace(calibrate_json);
  const std::string key = "\"odocal_version\":\"";
  const size_t begin = line.find(key);
  if (begin == std::string::npos) return line;  // Kept to fail.
  const size_t end = line.find('"', begin + key.size()) + 1;
  return line.insert(end, ",\"input\":\"" + input + "\"");
}

// 'line' without the "resume" key batch appends to every line (the
// fingerprints of apps/batch_resume.h, tested in batch_resume_test.cc); a
// line without it, or with another shape, is returned whole (to fail).
std::string WithoutResumeKey(const std::string& line) {
  // ,"resume":{"options":"<16 hex>","input":"<16 hex or empty>"}} at the
  // end (no <regex>: GCC 12's trips -Wmaybe-uninitialized in the sanitizer
  // build).
  const std::string head = ",\"resume\":{\"options\":\"";
  const size_t at = line.rfind(head);
  if (at == std::string::npos) return line;
  const auto hex = [](const std::string& text) {
    return text.find_first_not_of("0123456789abcdef") == std::string::npos;
  };
  const std::string rest = line.substr(at + head.size());
  const std::string middle = "\",\"input\":\"";
  const std::string tail = "\"}}";
  if (rest.size() < 16 + middle.size() + tail.size() ||
      !hex(rest.substr(0, 16)) || rest.compare(16, middle.size(), middle) ||
      rest.compare(rest.size() - tail.size(), tail.size(), tail)) {
    return line;
  }
  const std::string input = rest.substr(
      16 + middle.size(), rest.size() - tail.size() - 16 - middle.size());
  if (!(input.empty() || (input.size() == 16 && hex(input)))) return line;
  return line.substr(0, at) + "}";
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  size_t begin = 0;
  while (begin < text.size()) {
    const size_t end = text.find('\n', begin);
    if (end == std::string::npos) {
      lines.push_back(text.substr(begin));  // Unterminated: kept to fail.
      break;
    }
    lines.push_back(WithoutResumeKey(text.substr(begin, end - begin)));
    begin = end + 1;
  }
  return lines;
}

class BatchTest : public ::testing::Test {
 protected:
  static constexpr int kNumDatasets = 4;

  // Simulated datasets with different errors and noise, and what
  // `calibrate --json` writes for each (the reference).
  static void SetUpTestSuite() {
    root_ = new std::string(MakeTempDir("batch"));
    datasets_ = new std::vector<std::string>();
    reference_ = new std::vector<std::string>();
    for (int i = 0; i < kNumDatasets; ++i) {
      const std::string dir = *root_ + "/robot-" + std::to_string(i);
      const CliResult simulated = RunOdocal(
          "simulate --out=" + ShellQuote(dir) + " --name=robot-" +
          std::to_string(i) + " --side_m=" + std::to_string(2 + i) +
          " --runs_per_direction=3 --e_b=" + std::to_string(0.99 + 0.004 * i) +
          " --e_d=" + std::to_string(1.006 - 0.003 * i) +
          " --endpoint_std_m=0.02 --seed=" + std::to_string(11 + i));
      ASSERT_EQ(simulated.exit_code, 0) << simulated.err;
      datasets_->push_back(dir);
      const std::string json = dir + ".json";
      const CliResult calibrated = RunOdocal("calibrate " + ShellQuote(dir) +
                                             " --json=" + ShellQuote(json));
      ASSERT_EQ(calibrated.exit_code, 0) << calibrated.err;
      reference_->push_back(ReadFile(json));
    }
    bad_yaml_ = new std::string(*root_ + "/bad-yaml");
    const CliResult made =
        RunOdocal("simulate --out=" + ShellQuote(*bad_yaml_));
    ASSERT_EQ(made.exit_code, 0) << made.err;
    std::ofstream(*bad_yaml_ + "/dataset.yaml")
        << "format: odocal/1\nrobot: [\n";
  }

  static void TearDownTestSuite() {
    delete root_;
    delete datasets_;
    delete reference_;
    delete bad_yaml_;
  }

  static std::string Quoted(const std::vector<std::string>& paths) {
    std::string args;
    for (const std::string& path : paths) args += " " + ShellQuote(path);
    return args;
  }

  static std::string* root_;
  static std::vector<std::string>* datasets_;
  static std::vector<std::string>*
      reference_;  // calibrate --json, per dataset.
  static std::string* bad_yaml_;
};

std::string* BatchTest::root_ = nullptr;
std::vector<std::string>* BatchTest::datasets_ = nullptr;
std::vector<std::string>* BatchTest::reference_ = nullptr;
std::string* BatchTest::bad_yaml_ = nullptr;

TEST_F(BatchTest, EachLineIsCalibratesJsonInInputOrderWhateverTheJobs) {
  const std::vector<int> order = {2, 0, 3, 1, 2};
  std::vector<std::string> paths;
  for (int i : order) paths.push_back((*datasets_)[i]);
  for (int jobs : {1, 2, 3}) {
    const std::string out = MakeTempDir("batch-out") + "/results.jsonl";
    const CliResult result =
        RunOdocal("batch --progress --jobs=" + std::to_string(jobs) +
                  " --jsonl=" + ShellQuote(out) + Quoted(paths));
    ASSERT_EQ(result.exit_code, 0) << result.err;
    const std::vector<std::string> lines = Lines(ReadFile(out));
    ASSERT_EQ(lines.size(), order.size()) << "jobs " << jobs;
    for (size_t k = 0; k < order.size(); ++k) {
      EXPECT_EQ(lines[k], BatchLine((*reference_)[order[k]], paths[k]))
          << "jobs " << jobs << ", line " << k;
    }
    // Progress on stderr, one line per dataset.
    EXPECT_NE(result.err.find("[5/5]"), std::string::npos) << result.err;
    EXPECT_TRUE(result.out.empty()) << result.out;
  }
}

TEST_F(BatchTest,
       AFailingDatasetGivesAnErrorObjectAndTheOthersGoOnWithExitFour) {
  const std::string missing = *root_ + "/no-such-robot";
  const std::vector<std::string> paths = {
      (*datasets_)[0], missing, *bad_yaml_, (*datasets_)[1]};
  const std::string out = MakeTempDir("batch-fail") + "/results.jsonl";
  const CliResult result = RunOdocal(
      "batch --progress --jobs=2 --jsonl=" + ShellQuote(out) + Quoted(paths));
  EXPECT_EQ(result.exit_code, 4) << result.err;
  const std::vector<std::string> lines = Lines(ReadFile(out));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], BatchLine((*reference_)[0], paths[0]));
  EXPECT_EQ(lines[3], BatchLine((*reference_)[1], paths[3]));
  for (size_t k : {1u, 2u}) {
    const nlohmann::json error = nlohmann::json::parse(lines[k]);
    ASSERT_TRUE(error.is_object()) << lines[k];
    EXPECT_EQ(error.size(), 3u) << lines[k];  // input, dataset, error.
    EXPECT_EQ(error.value("input", ""), paths[k]);
    EXPECT_FALSE(error.value("dataset", "").empty());
    EXPECT_FALSE(error.value("error", "").empty()) << lines[k];
  }
  // The loader's message names the file that is wrong.
  EXPECT_NE(lines[2].find("dataset.yaml"), std::string::npos) << lines[2];
  EXPECT_NE(result.err.find("[2/4]"), std::string::npos) << result.err;
}

TEST_F(BatchTest, ManyDatasetsGiveTheSameFileWithOneOrFourJobs) {
  // More datasets than the reorder window (2 x jobs), with a failure inside.
  std::vector<std::string> paths;
  for (int r = 0; r < 4; ++r) {
    for (const std::string& path : *datasets_) paths.push_back(path);
  }
  paths.insert(paths.begin() + 7, *bad_yaml_);
  const std::string dir = MakeTempDir("batch-many");
  const CliResult one =
      RunOdocal("batch --jobs=1 --jsonl=" + ShellQuote(dir + "/one.jsonl") +
                Quoted(paths));
  const CliResult four =
      RunOdocal("batch --jobs=4 --jsonl=" + ShellQuote(dir + "/four.jsonl") +
                Quoted(paths));
  EXPECT_EQ(one.exit_code, 4) << one.err;
  EXPECT_EQ(four.exit_code, 4) << four.err;
  const std::string content = ReadFile(dir + "/one.jsonl");
  EXPECT_EQ(Lines(content).size(), paths.size());
  EXPECT_EQ(ReadFile(dir + "/four.jsonl"), content);
  const std::vector<std::string> lines = Lines(content);
  for (size_t k = 0; k < paths.size() && k < lines.size(); ++k) {
    if (paths[k] == *bad_yaml_) continue;
    const size_t i = std::find(datasets_->begin(), datasets_->end(), paths[k]) -
                     datasets_->begin();
    EXPECT_EQ(lines[k], BatchLine((*reference_)[i], paths[k])) << k;
  }
  // Only the output file: the temporary was renamed over it.
  std::vector<std::string> names = ListDir(dir);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"four.jsonl", "one.jsonl"}));
}

TEST_F(BatchTest, ShardsSplitTheInputRoundRobinByPosition) {
  std::vector<std::string> paths = *datasets_;
  paths.push_back((*datasets_)[0]);
  paths.push_back(*bad_yaml_);
  paths.push_back((*datasets_)[2]);  // 7 entries.
  const std::string dir = MakeTempDir("batch-shard");
  const CliResult full = RunOdocal(
      "batch --jsonl=" + ShellQuote(dir + "/all.jsonl") + Quoted(paths));
  ASSERT_EQ(full.exit_code, 4) << full.err;
  const std::vector<std::string> all = Lines(ReadFile(dir + "/all.jsonl"));
  ASSERT_EQ(all.size(), paths.size());
  constexpr size_t kShards = 3;
  for (size_t i = 0; i < kShards; ++i) {
    const std::string out = dir + "/shard-" + std::to_string(i) + ".jsonl";
    const CliResult shard =
        RunOdocal("batch --jobs=2 --shard=" + std::to_string(i) + "/" +
                  std::to_string(kShards) + " --jsonl=" + ShellQuote(out) +
                  Quoted(paths));
    std::vector<std::string> expected;
    bool any_failed = false;
    for (size_t k = i; k < paths.size(); k += kShards) {
      expected.push_back(all[k]);
      any_failed |= paths[k] == *bad_yaml_;
    }
    EXPECT_EQ(shard.exit_code, any_failed ? 4 : 0) << shard.err;
    EXPECT_EQ(Lines(ReadFile(out)), expected) << "shard " << i;
  }
}

TEST_F(BatchTest, ManifestGivesTheSameResultsAsArguments) {
  const std::string dir = MakeTempDir("batch-manifest");
  {
    std::ofstream manifest(dir + "/fleet.txt");
    manifest << "# fleet of 2026-12-01\n\n"
             << "  " << (*datasets_)[1] << "  \n"
             << (*datasets_)[0] << "\r\n"
             << "\t\n"
             << (*datasets_)[3] << "\n";
  }
  const CliResult from_manifest =
      RunOdocal("batch --jobs=2 --manifest=" + ShellQuote(dir + "/fleet.txt") +
                " --jsonl=" + ShellQuote(dir + "/m.jsonl"));
  ASSERT_EQ(from_manifest.exit_code, 0) << from_manifest.err;
  EXPECT_EQ(
      Lines(ReadFile(dir + "/m.jsonl")),
      (std::vector<std::string>{BatchLine((*reference_)[1], (*datasets_)[1]),
                                BatchLine((*reference_)[0], (*datasets_)[0]),
                                BatchLine((*reference_)[3], (*datasets_)[3])}));
}

TEST_F(BatchTest, UnusableManifestIsExitThreeAndWritesNothing) {
  const std::string dir = MakeTempDir("batch-badmanifest");
  const std::string out = dir + "/out.jsonl";
  const CliResult missing =
      RunOdocal("batch --manifest=" + ShellQuote(dir + "/none.txt") +
                " --jsonl=" + ShellQuote(out));
  EXPECT_EQ(missing.exit_code, 3) << missing.err;
  EXPECT_NE(missing.err.find("none.txt"), std::string::npos) << missing.err;
  std::ofstream(dir + "/empty.txt") << "# nothing here\n\n";
  const CliResult empty =
      RunOdocal("batch --manifest=" + ShellQuote(dir + "/empty.txt") +
                " --jsonl=" + ShellQuote(out));
  EXPECT_EQ(empty.exit_code, 3) << empty.err;
  EXPECT_NE(empty.err.find("empty.txt"), std::string::npos) << empty.err;
  EXPECT_FALSE(FileExists(out));
}

TEST_F(BatchTest, BadCommandLinesAreUsageErrorsAndWriteNothing) {
  const std::string dir = MakeTempDir("batch-usage");
  const std::string out = " --jsonl=" + ShellQuote(dir + "/out.jsonl");
  const std::string one = " " + ShellQuote((*datasets_)[0]);
  for (const std::string& args :
       {std::string("batch") + one,  // No --jsonl.
        "batch" + out,               // No datasets.
        "batch --shard=3/3" + out + one,
        "batch --shard=1" + out + one,
        "batch --shard=a/2" + out + one,
        "batch --jobs=-1" + out + one,
        "batch --methods=bogus" + out + one,
        "batch --bogus=1" + out + one,
        "batch --manifest=" + ShellQuote(dir + "/m.txt") + out + one}) {
    const CliResult result = RunOdocal(args);
    EXPECT_EQ(result.exit_code, 2) << args << "\n" << result.err;
    EXPECT_FALSE(result.err.empty()) << args;
  }
  EXPECT_TRUE(ListDir(dir).empty());
}

TEST_F(BatchTest, MethodsAreCalibratesMethods) {
  const std::string dir = MakeTempDir("batch-methods");
  const std::string methods = "--methods=coupled_y,umbmark";
  const CliResult calibrated =
      RunOdocal("calibrate " + ShellQuote((*datasets_)[2]) + " " + methods +
                " --json=" + ShellQuote(dir + "/ref.json"));
  ASSERT_EQ(calibrated.exit_code, 0) << calibrated.err;
  const CliResult batch = RunOdocal("batch " + methods +
                                    " --jsonl=" + ShellQuote(dir + "/b.jsonl") +
                                    " " + ShellQuote((*datasets_)[2]));
  ASSERT_EQ(batch.exit_code, 0) << batch.err;
  const std::vector<std::string> lines = Lines(ReadFile(dir + "/b.jsonl"));
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], BatchLine(ReadFile(dir + "/ref.json"), (*datasets_)[2]));
  const nlohmann::json parsed = nlohmann::json::parse(lines[0]);
  EXPECT_EQ(parsed.at("estimates").size(), 2u) << lines[0];
}

TEST_F(BatchTest, RefinementFlagsAreCalibratesFlags) {
  const std::string dir = MakeTempDir("batch-refined");
  const std::string flags =
      "--methods=refined,umbmark --loss=huber --start=given "
      "--max_iterations=30";
  const CliResult calibrated =
      RunOdocal("calibrate " + ShellQuote((*datasets_)[1]) + " " + flags +
                " --json=" + ShellQuote(dir + "/ref.json"));
  ASSERT_EQ(calibrated.exit_code, 0) << calibrated.err;
  const CliResult batch = RunOdocal("batch --jobs=2 " + flags +
                                    " --jsonl=" + ShellQuote(dir + "/b.jsonl") +
                                    " " + ShellQuote((*datasets_)[1]));
  ASSERT_EQ(batch.exit_code, 0) << batch.err;
  EXPECT_EQ(Lines(ReadFile(dir + "/b.jsonl")),
            std::vector<std::string>{
                BatchLine(ReadFile(dir + "/ref.json"), (*datasets_)[1])});
  EXPECT_EQ(
      RunOdocal("batch --loss=bogus --jsonl=" + ShellQuote(dir + "/x.jsonl") +
                " " + ShellQuote((*datasets_)[1]))
          .exit_code,
      2);
}

TEST_F(BatchTest, DashWritesTheLinesToStdout) {
  const CliResult result =
      RunOdocal("batch --jsonl=- " + ShellQuote((*datasets_)[3]) + " " +
                ShellQuote((*datasets_)[0]));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(
      Lines(result.out),
      (std::vector<std::string>{BatchLine((*reference_)[3], (*datasets_)[3]),
                                BatchLine((*reference_)[0], (*datasets_)[0])}));
}

TEST_F(BatchTest, UnwritableOutputIsExitThree) {
  const std::string out =
      MakeTempDir("batch-unwritable") + "/no/such/dir.jsonl";
  const CliResult result = RunOdocal("batch --jsonl=" + ShellQuote(out) + " " +
                                     ShellQuote((*datasets_)[0]));
  EXPECT_EQ(result.exit_code, 3) << result.err;
  EXPECT_NE(result.err.find("dir.jsonl"), std::string::npos) << result.err;
}

}  // namespace
}  // namespace odocal::testing
