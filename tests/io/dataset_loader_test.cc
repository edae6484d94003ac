// Tests of LoadDataset: what a path may name, and the corpus of broken
// datasets in tests/data/bad (one directory per bad-input class), each
// refused with one line naming the file and what is wrong.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "io/test_files.h"
#include "odocal/dataset.h"
#include "odocal/simulation.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using ::odocal::testing::MakeTempDir;

TEST(LoadDataset, AcceptsThePathOfTheManifestItself) {
  SimulationOptions options;
  options.nominal = PaperRobot();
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

// A minimal UMBmark dataset in 'dir' whose two runs name 'cw_file' and
// 'ccw_file' as their encoder logs.
void WriteTwoRunDataset(const std::string& dir,
                        const std::string& cw_file,
                        const std::string& ccw_file) {
  std::filesystem::create_directories(dir);
  testing::WriteText(dir + "/dataset.yaml",
                     "format: odocal/1\n"
                     "robot: {counts_per_rev: 100, wheel_diameter_m: 0.1, "
                     "wheelbase_m: 0.3}\n"
                     "experiment: {type: umbmark, side_m: 1.0}\n"
                     "runs:\n"
                     "  - {id: cw, direction: cw, encoders: " +
                         cw_file +
                         ", end: {x_m: 0, y_m: 0}}\n"
                         "  - {id: ccw, direction: ccw, encoders: " +
                         ccw_file + ", end: {x_m: 0, y_m: 0}}\n");
}

// Read once: the unknown-column warning of the shared file appears once,
// and both runs get its samples.
TEST(LoadDataset, ReadsACsvNamedBySeveralRunsOnce) {
  const std::string dir = MakeTempDir("shared-csv") + "/data";
  WriteTwoRunDataset(dir, "log.csv", "./sub/../log.csv");
  testing::WriteText(dir + "/log.csv",
                     "t_s,left_ticks,right_ticks,extra\n0,0,0,a\n1,5,6,b\n");
  std::filesystem::create_directories(dir + "/sub");
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(LoadDataset(dir, &dataset, &error)) << error;
  ASSERT_EQ(dataset.runs.size(), 2u);
  EXPECT_EQ(dataset.runs[1].encoders.size(), 2u);
  EXPECT_EQ(dataset.runs[1].encoders[1].right_ticks, 6);
  EXPECT_EQ(dataset.warnings,
            (std::vector<std::string>{
                dir + "/log.csv:1: header: unknown column \"extra\" ignored"}));
}

// Run files outside the directory load only when allowed, and then no
// message quotes their content.
TEST(LoadDataset, ReadsRunFilesOutsideTheDirectoryOnlyWhenAllowed) {
  const std::string root = MakeTempDir("outside");
  WriteTwoRunDataset(root + "/data", "../shared.csv", root + "/shared.csv");
  testing::WriteText(root + "/shared.csv",
                     "t_s,left_ticks,right_ticks\n0,0,0\n1,5,6\n");
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(LoadDataset(root + "/data", &dataset, &error));
  EXPECT_NE(error.find("runs[0].encoders: \"../shared.csv\" leads outside"),
            std::string::npos)
      << error;
  LoadOptions outside;
  outside.allow_outside = true;
  ASSERT_TRUE(LoadDataset(root + "/data", outside, &dataset, &error)) << error;
  EXPECT_EQ(dataset.runs[0].encoders[1].left_ticks, 5);

  testing::WriteText(root + "/shared.csv",
                     "t_s,left_ticks,right_ticks\n0,0,0\n1,secret,6\n");
  EXPECT_FALSE(LoadDataset(root + "/data", outside, &dataset, &error));
  EXPECT_NE(error.find(":3: left_ticks: expected an integer, got (text not "
                       "shown)"),
            std::string::npos)
      << error;
  EXPECT_EQ(error.find("secret"), std::string::npos) << error;
}

TEST(LoadDataset, FollowsASymbolicLinkThatStaysInsideTheDirectory) {
  const std::string dir = MakeTempDir("inside-link") + "/data";
  WriteTwoRunDataset(dir, "cw.csv", "logs/ccw.csv");
  std::filesystem::create_directories(dir + "/logs");
  testing::WriteText(dir + "/logs/ccw.csv",
                     "t_s,left_ticks,right_ticks\n0,0,0\n1,5,6\n");
  std::filesystem::create_symlink("logs/ccw.csv", dir + "/cw.csv");
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(LoadDataset(dir, &dataset, &error)) << error;
}

// A plain run-file name is resolved with one lstat (util/paths.h,
// CanonicalInDir): a name that is a symbolic link out of the directory is
// still refused as one, and a dataset reached through a linked directory
// still reads its plain names as inside.
TEST(LoadDataset, RefusesAPlainNameThatLinksOutAndReadsThroughALinkedDir) {
  const std::string root = MakeTempDir("plain-link");
  WriteTwoRunDataset(root + "/data", "cw.csv", "ccw.csv");
  const std::string log = "t_s,left_ticks,right_ticks\n0,0,0\n1,5,6\n";
  testing::WriteText(root + "/shared.csv", log);
  testing::WriteText(root + "/data/ccw.csv", log);
  std::filesystem::create_symlink("../shared.csv", root + "/data/cw.csv");
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(LoadDataset(root + "/data", &dataset, &error));
  EXPECT_NE(error.find("runs[0].encoders: \"cw.csv\" leads outside the "
                       "dataset directory (a symbolic link)"),
            std::string::npos)
      << error;

  std::filesystem::remove(root + "/data/cw.csv");
  testing::WriteText(root + "/data/cw.csv", log);
  std::filesystem::create_directory_symlink("data", root + "/linked");
  ASSERT_TRUE(LoadDataset(root + "/linked", &dataset, &error)) << error;
  EXPECT_EQ(dataset.runs[0].encoders[1].right_ticks, 6);
}

// What stands where a dataset's files go and is no regular file is refused
// from the open descriptor's fstat, at once (a FIFO without a writer would
// block a read forever; this test would hang, not fail, without that:
// ctest's timeout catches it): a FIFO as a run's CSV and as dataset.yaml, a
// directory as dataset.yaml; and a dataset.yaml that is a dangling link is
// there (named, not "missing"), though it cannot be opened.
TEST(LoadDataset, RefusesAFifoOrADirectoryAsItsFilesWithoutBlocking) {
  const std::string root = MakeTempDir("special-files");
  WriteTwoRunDataset(root + "/fifo-log", "cw.csv", "ccw.csv");
  testing::WriteText(root + "/fifo-log/ccw.csv",
                     "t_s,left_ticks,right_ticks\n0,0,0\n1,5,6\n");
  ASSERT_EQ(::mkfifo((root + "/fifo-log/cw.csv").c_str(), 0600), 0);
  std::filesystem::create_directories(root + "/fifo-manifest");
  ASSERT_EQ(::mkfifo((root + "/fifo-manifest/dataset.yaml").c_str(), 0600), 0);
  std::filesystem::create_directories(root + "/dir-manifest/dataset.yaml");
  std::filesystem::create_directories(root + "/dangling");
  std::filesystem::create_symlink("nowhere.yaml",
                                  root + "/dangling/dataset.yaml");
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(LoadDataset(root + "/fifo-log", &dataset, &error));
  EXPECT_EQ(error,
            root +
                "/fifo-log/cw.csv: cannot open file: not a regular file (a "
                "FIFO) (runs[0].encoders in " +
                root + "/fifo-log/dataset.yaml)");
  EXPECT_FALSE(LoadDataset(root + "/fifo-manifest", &dataset, &error));
  EXPECT_EQ(error,
            root +
                "/fifo-manifest/dataset.yaml: cannot open file: not a regular "
                "file (a FIFO)");
  EXPECT_FALSE(LoadDataset(root + "/dir-manifest/", &dataset, &error));
  EXPECT_EQ(error,
            root +
                "/dir-manifest/dataset.yaml: cannot open file: not a regular "
                "file (a directory)");
  EXPECT_FALSE(LoadDataset(root + "/dangling", &dataset, &error));
  EXPECT_EQ(error,
            root + "/dangling/dataset.yaml: cannot open file: no such file");
}

// Refused from its size (a sparse 2 GiB file: no disk space, and no 2 GiB
// read).
TEST(LoadDataset, RefusesAHugeManifestBeforeReadingIt) {
  const std::string dir = MakeTempDir("huge-manifest");
  testing::WriteText(dir + "/dataset.yaml", "format: odocal/1\n");
  std::filesystem::resize_file(dir + "/dataset.yaml", uintmax_t{2} << 30);
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(LoadDataset(dir, &dataset, &error));
  EXPECT_EQ(error,
            dir +
                "/dataset.yaml: file too large (2147483648 bytes; the limit "
                "is 1 MiB)");
}

// Root reads any file, so the case exists only for other users.
TEST(LoadDataset, CallsAnUnreadableManifestUnreadableNotMissing) {
  if (::geteuid() == 0) GTEST_SKIP() << "root can read a mode-000 file";
  const std::string dir = MakeTempDir("unreadable");
  testing::WriteText(dir + "/dataset.yaml", "format: odocal/1\n");
  std::filesystem::permissions(dir + "/dataset.yaml",
                               std::filesystem::perms::none);
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(LoadDataset(dir, &dataset, &error));
  EXPECT_EQ(error,
            dir +
                "/dataset.yaml: cannot open file: Permission denied (the "
                "file exists but is not readable)");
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
