// Tests of LoadDataset: what a path may name, and the corpus of broken
// datasets in tests/data/bad (one directory per bad-input class), each
// refused with one line naming the file and what is wrong.
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/dataset.h"
#include "odocal/simulation.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using ::odocal::testing::MakeTempDir;

TEST(LoadDataset, AcceptsThePathOfTheManifestItself) {
  SimulationOptions options;
  options.runs_per_direction = 1;
  Dataset simulated;
  std::string error;
  ASSERT_TRUE(SimulateUmbmark(options, &simulated, &error)) << error;
  const std::string dir = MakeTempDir("manifest-path") + "/data";
  ASSERT_TRUE(WriteDataset(simulated, dir, &error)) << error;
  Dataset loaded;
  ASSERT_TRUE(LoadDataset(dir + "/dataset.yaml", &loaded, &error)) << error;
  EXPECT_EQ(loaded.runs.size(), 2u);
}

TEST(LoadDataset, RefusesAPathThatIsNoDirectory) {
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(LoadDataset("/nonexistent/odocal/dataset", &dataset, &error));
  EXPECT_EQ(error, "/nonexistent/odocal/dataset: no such directory");
}

// Every directory of tests/data/bad is a broken dataset; its file
// 'expected_error' lists substrings the one-line error must contain.
std::vector<std::string> BadCorpus() {
  std::vector<std::string> dirs;
  for (const auto& entry :
       std::filesystem::directory_iterator(ODOCAL_TEST_DATA_DIR "/bad")) {
    if (entry.is_directory()) dirs.push_back(entry.path().string());
  }
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

std::vector<std::string> ExpectedSubstrings(const std::string& dir) {
  std::istringstream in(testing::ReadFile(dir + "/expected_error"));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

TEST(LoadDataset, RefusesEveryBrokenDatasetOfTheCorpusWithOneNamedLine) {
  const std::vector<std::string> corpus = BadCorpus();
  ASSERT_GE(corpus.size(), 30u);
  for (const std::string& dir : corpus) {
    SCOPED_TRACE(dir);
    const std::vector<std::string> expected = ExpectedSubstrings(dir);
    ASSERT_FALSE(expected.empty()) << "no expected_error";
    Dataset dataset;
    std::string error;
    EXPECT_FALSE(LoadDataset(dir, &dataset, &error));
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    for (const std::string& part : expected) {
      EXPECT_NE(error.find(part), std::string::npos)
          << "error: " << error << "\nexpected to contain: " << part;
    }
  }
}

// The classes the issue lists, each a directory of the corpus.
TEST(LoadDataset, CorpusCoversEveryBadInputClassOfTheIssue) {
  for (const char* name : {"missing-manifest",
                           "yaml-syntax-error",
                           "unknown-format",
                           "robot-missing-wheelbase",
                           "robot-negative-diameter",
                           "robot-non-numeric-wheelbase",
                           "robot-zero-counts-per-rev",
                           "empty-runs",
                           "unknown-direction",
                           "duplicate-ids",
                           "missing-encoder-file",
                           "empty-csv",
                           "binary-csv",
                           "wrong-header",
                           "non-integer-count",
                           "short-row",
                           "nan-time",
                           "backwards-time",
                           "nan-end",
                           "missing-end",
                           "optiodom-missing-run",
                           "optiodom-extra-run",
                           "optiodom-short-row"}) {
    EXPECT_TRUE(std::filesystem::is_directory(
        std::string(ODOCAL_TEST_DATA_DIR) + "/bad/" + name))
        << name;
  }
}

TEST(LoadDataset, AcceptsANullErrorPointer) {
  Dataset dataset;
  EXPECT_FALSE(LoadDataset("/nonexistent/odocal/dataset", &dataset, nullptr));
  EXPECT_FALSE(LoadDataset(ODOCAL_TEST_DATA_DIR "/bad/unknown-format",
                           &dataset,
                           /*error=*/nullptr));
}

}  // namespace
}  // namespace odocal
