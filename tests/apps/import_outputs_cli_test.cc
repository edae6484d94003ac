// The outputs of `odocal import` (issue 30): --out=- is refused, --out may
// not be the directory of an input, a stop signal leaves no temporary (the
// dataset being written, a bag's decompressed copy in TMPDIR), and two
// imports into one --out leave one of the two datasets whole. Bags written
// by others' code (tests/bag/fixtures/: @mcap/core; write_cdr.js and
// Python's sqlite3 for a zstd-compressed rosbag2 directory).
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "apps/shell_util.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util/cli.h"

namespace odocal::testing {
namespace {

using ::testing::HasSubstr;

const std::string kBagFixtures = ODOCAL_BAG_FIXTURES_DIR;
const std::string kRosFixtures = ODOCAL_ROS_FIXTURES_DIR;
const std::string kNode = ODOCAL_NODE;
const std::string kPython = "/usr/bin/python3";

constexpr char kConfig[] =
    "robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385, counts_per_rev: "
    "10000}\nexperiment: {type: umbmark, side_m: 2}\n"
    "wheels: {source: joint_state, topic: /joint_states, left_joint: "
    "left_wheel_joint, right_joint: right_wheel_joint}\n";

// A session of 4 * runs squares in 'dir' ("session.mcap", or with 'rosbag2'
// the directory "session" with one zstd-compressed .db3 and TF truth).
void WriteSession(const std::string& dir, int runs, double e_b, bool rosbag2) {
  const std::string sim = dir + "/simulated";
  ASSERT_EQ(
      RunOdocal("simulate --out=" + ShellQuote(sim) +
                " --side_m=2 --runs_per_direction=" + std::to_string(2 * runs) +
                " --e_b=" + std::to_string(e_b))
          .exit_code,
      0);
  const std::string spec = ShellQuote(dir + "/spec.json");
  std::string command =
      kPython + " " + ShellQuote(kRosFixtures + "/session_spec.py") + " " +
      ShellQuote(sim) + " " + spec + (rosbag2 ? " --truth=tf" : "") + " && ";
  if (rosbag2) {
    command += kNode + " " + ShellQuote(kBagFixtures + "/write_cdr.js") + " " +
               spec + " " + ShellQuote(dir + "/cdr.json") + " && " + kPython +
               " " + ShellQuote(kBagFixtures + "/write_ros2_sqlite.py") + " " +
               ShellQuote(dir + "/cdr.json") + " " +
               ShellQuote(dir + "/session") + " --node=" + ShellQuote(kNode) +
               " --schema=jazzy --compression=file";
  } else {
    command += kNode + " " + ShellQuote(kBagFixtures + "/write_mcap.js") + " " +
               spec + " " + ShellQuote(dir + "/session.mcap");
  }
  const std::string log = dir + "/writer.log";
  ASSERT_EQ(std::system((command + " >" + log + " 2>&1").c_str()), 0)
      << command << "\n"
      << ReadFile(log);
}

std::string WriteConfig(const std::string& path, const std::string& extra) {
  std::ofstream(path) << kConfig << extra;
  return path;
}

TEST(ImportOutputsCli, RefusesAStreamAndTheDirectoryOfAnInput) {
  const std::string dir = MakeTempDir("import_out");
  WriteSession(dir, 1, 0.99, false);
  const std::string bag = ShellQuote(dir + "/session.mcap");
  const std::string mocap =
      "ground_truth: {source: pose, topic: /mocap/robot/pose}\n";
  // --out=-: a dataset is a directory; no directory "-" appears.
  std::string err;
  EXPECT_EQ(RunScript("cd " + ShellQuote(dir) + " && \"$ODOCAL\" import " +
                          bag + " --config=" +
                          ShellQuote(WriteConfig(dir + "/c.yaml", mocap)) +
                          " --out=-",
                      &err),
            2);
  EXPECT_THAT(err, HasSubstr("--out=-: a dataset is a directory"));
  EXPECT_FALSE(FileExists(dir + "/-"));
  // The config, named dataset.yaml, in the --out directory.
  const std::string config_dir = MakeTempDir("import_cfg");
  const std::string config = WriteConfig(config_dir + "/dataset.yaml", mocap);
  const std::string before = ReadFile(config);
  CliResult result =
      RunOdocal("import " + bag + " --config=" + ShellQuote(config) +
                " --out=" + ShellQuote(config_dir));
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_THAT(result.err, HasSubstr("would overwrite the input"));
  EXPECT_EQ(ReadFile(config), before);
  // The ends file, named run-01.csv, in the --out directory (the config
  // elsewhere names it by its absolute path).
  const std::string ends_dir = MakeTempDir("import_ends");
  std::ofstream(ends_dir + "/run-01.csv")
      << "run,x_m,y_m\n1,0.01,0.02\n2,0.01,0.02\n3,0.01,0.02\n4,0.01,0.02\n";
  const std::string ends_before = ReadFile(ends_dir + "/run-01.csv");
  result = RunOdocal("import " + bag + " --config=" +
                     ShellQuote(WriteConfig(
                         dir + "/ends.yaml",
                         "runs: {ends_file: " + ends_dir + "/run-01.csv}\n")) +
                     " --out=" + ShellQuote(ends_dir));
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_THAT(
      result.err,
      HasSubstr("would overwrite the input " + ends_dir + "/run-01.csv"));
  EXPECT_EQ(ReadFile(ends_dir + "/run-01.csv"), ends_before);
  // A directory holding other files is not replaced.
  const std::string notes = MakeTempDir("import_notes");
  std::ofstream(notes + "/notes.txt") << "mine\n";
  result =
      RunOdocal("import " + bag + " --config=" + ShellQuote(dir + "/c.yaml") +
                " --out=" + ShellQuote(notes));
  EXPECT_EQ(result.exit_code, 3) << result.err;
  EXPECT_THAT(result.err, HasSubstr("holds more than an odocal dataset"));
  EXPECT_EQ(ListDir(notes), std::vector<std::string>{"notes.txt"});
}

TEST(ImportOutputsCli, StopSignalsLeaveNoTemporary) {
  // A zstd-compressed rosbag2 file is decompressed into TMPDIR first. The
  // import is signalled as soon as that copy appears (polled every 10 ms);
  // afterwards TMPDIR is empty, --out does not exist and nothing is left
  // beside it. An attempt in which the import ended before the signal
  // proves nothing; at least one of five must be stopped.
  const std::string dir = MakeTempDir("import_signal");
  WriteSession(dir, 8, 0.99, true);
  const std::string config = WriteConfig(
      dir + "/tf.yaml",
      "ground_truth: {source: tf, parent_frame: world, child_frame: robot}\n");
  int stopped = 0;
  for (int attempt = 0; attempt < 5; ++attempt) {
    for (const auto& [name, number] :
         {std::pair<const char*, int>{"INT", 2}, {"TERM", 15}}) {
      const std::string tmp = MakeTempDir("import_tmpdir");
      const std::string out_parent = MakeTempDir("import_outdir");
      std::string err;
      const int status = RunScript(
          "TMPDIR=" + ShellQuote(tmp) + " \"$ODOCAL\" import " +
              ShellQuote(dir + "/session") + " --config=" + ShellQuote(config) +
              " --out=" + ShellQuote(out_parent + "/out") +
              " & pid=$!; for i in $(seq 3000); do "
              "[ -n \"$(ls " +
              ShellQuote(tmp) + ")\" ] && break; sleep 0.01; done; kill -" +
              name + " $pid; wait $pid",
          &err);
      EXPECT_TRUE(ListDir(tmp).empty()) << name << "\n" << err;
      if (status == 0) {
        EXPECT_EQ(ListDir(out_parent), std::vector<std::string>{"out"});
        continue;
      }
      EXPECT_EQ(status, 128 + number) << name << "\n" << err;
      EXPECT_THAT(err, HasSubstr("stopped by a signal"));
      EXPECT_TRUE(ListDir(out_parent).empty()) << name;
      ++stopped;
    }
  }
  EXPECT_GE(stopped, 1);
}

// The files of a dataset directory and their contents.
std::string Snapshot(const std::string& dir) {
  std::string text;
  for (const std::string& name : ListDir(dir)) {
    text += "== " + name + "\n" + ReadFile(dir + "/" + name);
  }
  return text;
}

TEST(ImportOutputsCli, ConcurrentImportsLeaveOneDatasetWhole) {
  // Two sessions with different errors (and so different counts), imported
  // at the same moment into one --out, again and again: --out is always
  // exactly one of the two datasets, never a mix.
  const std::string dir = MakeTempDir("import_race");
  WriteSession(dir + "/a", 1, 0.99, false);
  WriteSession(dir + "/b", 2, 1.01, false);
  const std::string config =
      WriteConfig(dir + "/c.yaml",
                  "ground_truth: {source: pose, topic: /mocap/robot/pose}\n");
  std::string snapshots[2];
  for (int k = 0; k < 2; ++k) {
    const std::string session = dir + (k == 0 ? "/a" : "/b");
    ASSERT_EQ(RunOdocal("import " + ShellQuote(session + "/session.mcap") +
                        " --config=" + ShellQuote(config) +
                        " --out=" + ShellQuote(session + "/alone"))
                  .exit_code,
              0);
    snapshots[k] = Snapshot(session + "/alone");
  }
  ASSERT_NE(snapshots[0], snapshots[1]);
  for (int round = 0; round < 8; ++round) {
    const std::string out = dir + "/out";
    std::string err;
    const std::string import =
        "\"$ODOCAL\" import --config=" + ShellQuote(config) +
        " --out=" + ShellQuote(out) + " ";
    const int status = RunScript(
        import + ShellQuote(dir + "/a/session.mcap") + " & a=$!; " + import +
            ShellQuote(dir + "/b/session.mcap") +
            " & b=$!; wait $a; sa=$?; wait $b; sb=$?; exit $((sa + sb))",
        &err);
    EXPECT_EQ(status, 0) << err;
    const std::string result = Snapshot(out);
    EXPECT_TRUE(result == snapshots[0] || result == snapshots[1])
        << "round " << round << ": a mixed dataset\n"
        << result;
    EXPECT_EQ(ListDir(dir).size(), 4u) << "a temporary left beside --out";
  }
}

}  // namespace
}  // namespace odocal::testing
