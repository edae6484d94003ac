// odocal batch under interruption and restart (issue 12.2) and its progress
// lines (issue 17.4), through the real binary.
#include <fstream>
#include <string>
#include <vector>

#include "apps/shell_util.h"
#include "gtest/gtest.h"
#include "test_util/cli.h"

namespace odocal::testing {
namespace {

class BatchResumeTest : public ::testing::Test {
 protected:
  // Six simulated datasets and a manifest naming them (plus a missing one,
  // so that error lines are resumed too).
  static void SetUpTestSuite() {
    root_ = new std::string(MakeTempDir("resume"));
    std::ofstream manifest(*root_ + "/fleet.txt");
    for (int i = 0; i < 6; ++i) {
      const std::string dir = *root_ + "/robot-" + std::to_string(i);
      const CliResult made = RunOdocal(
          "simulate --runs_per_direction=2 --endpoint_std_m=0.01 --seed=" +
          std::to_string(i + 1) + " --out=" + ShellQuote(dir));
      ASSERT_EQ(made.exit_code, 0) << made.err;
      manifest << dir << "\n";
      if (i == 2) manifest << *root_ << "/missing\n";
    }
  }
  static void TearDownTestSuite() { delete root_; }

  static std::string Batch(const std::string& jsonl) {
    return "batch --methods=umbmark,coupled --manifest=" +
           ShellQuote(*root_ + "/fleet.txt") + " --jsonl=" + ShellQuote(jsonl);
  }

  static std::string* root_;
};

std::string* BatchResumeTest::root_ = nullptr;

TEST_F(BatchResumeTest, ResumingATruncatedOutputGivesTheFreshRunByteForByte) {
  const std::string dir = MakeTempDir("resume-run");
  const CliResult fresh = RunOdocal(Batch(dir + "/fresh.jsonl"));
  ASSERT_EQ(fresh.exit_code, 4) << fresh.err;  // The missing dataset.
  const std::string expected = ReadFile(dir + "/fresh.jsonl");
  // Cut mid-line: after the 4th line (the error line) and 10 bytes of the
  // 5th.
  size_t cut = 0;
  for (int line = 0; line < 4; ++line) cut = expected.find('\n', cut) + 1;
  cut += 10;
  std::ofstream(dir + "/resumed.jsonl") << expected.substr(0, cut);
  const CliResult resumed =
      RunOdocal(Batch(dir + "/resumed.jsonl") + " --resume");
  EXPECT_EQ(resumed.exit_code, 4) << resumed.err;  // Kept error line counts.
  EXPECT_NE(resumed.err.find("kept 4 of 7 lines"), std::string::npos)
      << resumed.err;
  EXPECT_EQ(ReadFile(dir + "/resumed.jsonl"), expected);
  // A complete file keeps everything; no file is a fresh run.
  EXPECT_NE(RunOdocal(Batch(dir + "/resumed.jsonl") + " --resume")
                .err.find("kept 7 of 7 lines"),
            std::string::npos);
  EXPECT_EQ(RunOdocal(Batch(dir + "/new.jsonl") + " --resume").exit_code, 4);
  EXPECT_EQ(ReadFile(dir + "/new.jsonl"), expected);
}

TEST_F(BatchResumeTest, LinesOfAnotherInputAreRecomputed) {
  const std::string dir = MakeTempDir("resume-other");
  ASSERT_EQ(RunOdocal(Batch(dir + "/fresh.jsonl")).exit_code, 4);
  const std::string expected = ReadFile(dir + "/fresh.jsonl");
  // Swap the first two lines: neither matches its position any more.
  const size_t first = expected.find('\n') + 1;
  const size_t second = expected.find('\n', first) + 1;
  std::ofstream(dir + "/swapped.jsonl")
      << expected.substr(first, second - first) << expected.substr(0, first)
      << expected.substr(second);
  const CliResult resumed =
      RunOdocal(Batch(dir + "/swapped.jsonl") + " --resume");
  EXPECT_NE(resumed.err.find("kept 0 of 7 lines"), std::string::npos)
      << resumed.err;
  EXPECT_EQ(ReadFile(dir + "/swapped.jsonl"), expected);
}

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  for (size_t begin = 0, end;
       (end = text.find('\n', begin)) != std::string::npos;
       begin = end + 1) {
    lines.push_back(text.substr(begin, end - begin));
  }
  return lines;
}

std::string JoinLines(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

TEST_F(BatchResumeTest, KeepsOnlyLinesAFreshRunWithTheSameOptionsWrites) {
  // Each previous file below differs from the fresh output in one line (or
  // in the options it was computed with); --resume must keep the lines
  // before it and recompute from it on, giving the fresh output exactly.
  const std::string dir = MakeTempDir("resume-doctored");
  ASSERT_EQ(RunOdocal(Batch(dir + "/fresh.jsonl")).exit_code, 4);
  const std::string expected = ReadFile(dir + "/fresh.jsonl");
  const std::vector<std::string> fresh = SplitLines(expected);
  ASSERT_EQ(fresh.size(), 7u);
  ASSERT_NE(fresh[3].find("\"error\""), std::string::npos);  // The missing.
  const std::string missing = *root_ + "/missing";
  const auto resume = [&](const std::string& name,
                          std::vector<std::string> lines,
                          const std::string& kept) {
    SCOPED_TRACE(name);
    const std::string path = dir + "/" + name + ".jsonl";
    std::ofstream(path) << JoinLines(lines);
    const CliResult resumed = RunOdocal(Batch(path) + " --resume");
    EXPECT_EQ(resumed.exit_code, 4) << resumed.err;
    EXPECT_NE(resumed.err.find("kept " + kept + " of 7 lines"),
              std::string::npos)
        << resumed.err;
    EXPECT_EQ(ReadFile(path), expected);
  };
  // A success claimed for the input that fails: robot-2's result (with its
  // fingerprints) relabelled as the missing dataset's.
  std::vector<std::string> lines = fresh;
  const std::string robot_2 = *root_ + "/robot-2";
  lines[3] = lines[2];
  lines[3].replace(lines[3].find(robot_2), robot_2.size(), missing);
  resume("doctored", lines, "3");
  // A bare {"input": X} line.
  lines = fresh;
  lines[0] = "{\"input\": \"" + *root_ + "/robot-0\"}";
  resume("bare", lines, "0");
  // A line of another result format, fingerprints and all.
  lines = fresh;
  lines[1].replace(lines[1].find("odocal-result/1"), 15, "odocal-result/2");
  resume("format", lines, "1");
  // An estimate that is not usable in a line that claims success.
  lines = fresh;
  lines[4].replace(lines[4].find("\"usable\":true"), 13, "\"usable\":false");
  resume("unusable", lines, "4");
  // The fresh lines without their fingerprints (an older odocal's output).
  lines = fresh;
  for (std::string& line : lines) {
    const size_t at = line.rfind(",\"resume\":");
    line.erase(at, line.size() - 1 - at);
  }
  ASSERT_EQ(lines[0].back(), '}');
  resume("unfingerprinted", lines, "0");
  // Computed with other --methods, or other refinement options.
  for (const std::string& flags :
       {std::string("--methods=umbmark"),
        std::string("--methods=umbmark,coupled --loss=huber")}) {
    const std::string path = dir + "/other.jsonl";
    ASSERT_EQ(RunOdocal(Batch(path) + " " + flags).exit_code, 4);
    const CliResult resumed = RunOdocal(Batch(path) + " --resume");
    EXPECT_NE(resumed.err.find("kept 0 of 7 lines"), std::string::npos)
        << flags << "\n"
        << resumed.err;
    EXPECT_EQ(ReadFile(path), expected) << flags;
  }
  // An input changed since its line was written (a new modification time).
  std::ofstream(dir + "/changed.jsonl") << expected;
  const std::string yaml = *root_ + "/robot-5/dataset.yaml";
  const std::string content = ReadFile(yaml);
  std::ofstream(yaml, std::ios::app) << "# edited\n";
  const CliResult changed =
      RunOdocal(Batch(dir + "/changed.jsonl") + " --resume");
  EXPECT_NE(changed.err.find("kept 6 of 7 lines"), std::string::npos)
      << changed.err;
  std::ofstream(yaml) << content;
}

TEST_F(BatchResumeTest, SigintAndSigtermRemoveTheTemporaryAndKeepTheTarget) {
  // A long batch (the manifest 300 times, one job: several seconds even on an
  // idle machine, at a few hundred datasets a second) is signalled once its
  // progress shows the first dataset (polled every 50 ms, for at most 60 s:
  // a fixed wait failed under load, before the batch had begun); the target
  // keeps its previous content, no temporary remains.
  std::ofstream big(*root_ + "/big.txt");
  const std::string fleet = ReadFile(*root_ + "/fleet.txt");
  for (int r = 0; r < 300; ++r) big << fleet;
  big.close();
  for (const auto& [name, number] :
       {std::pair<const char*, int>{"INT", 2}, {"TERM", 15}}) {
    const std::string dir = MakeTempDir("interrupt");
    std::ofstream(dir + "/out.jsonl") << "previous\n";
    std::string err;
    const std::string log = ShellQuote(MakeTempDir("log") + "/err.txt");
    const int status = RunScript(
        "\"$ODOCAL\" batch --jobs=1 --progress --manifest=" +
            ShellQuote(*root_ + "/big.txt") +
            " --jsonl=" + ShellQuote(dir + "/out.jsonl") + " 2>" + log +
            " & pid=$!; for i in $(seq 1200); do grep -q '\\[1/' " + log +
            " && break; sleep 0.05; done; kill -" + name +
            " $pid; wait $pid; status=$?; cat " + log + " >&2; exit $status",
        &err);
    EXPECT_EQ(status, 128 + number) << name << "\n" << err;
    EXPECT_NE(err.find("[1/"), std::string::npos) << err;  // It had begun.
    EXPECT_NE(err.find("interrupted by signal"), std::string::npos) << err;
    EXPECT_EQ(ReadFile(dir + "/out.jsonl"), "previous\n");
    EXPECT_EQ(ListDir(dir), std::vector<std::string>{"out.jsonl"});
  }
}

TEST_F(BatchResumeTest, ProgressOnlyWithTheFlagWhenStderrIsNotATerminal) {
  const std::string dir = MakeTempDir("progress");
  // RunOdocal sends stderr to a file: no progress, no summary.
  const CliResult quiet = RunOdocal(Batch(dir + "/a.jsonl"));
  EXPECT_EQ(quiet.exit_code, 4);
  EXPECT_EQ(quiet.err.find("[1/7]"), std::string::npos) << quiet.err;
  EXPECT_EQ(quiet.err.find("datasets/s"), std::string::npos) << quiet.err;
  const CliResult loud = RunOdocal(Batch(dir + "/b.jsonl") + " --progress");
  EXPECT_NE(loud.err.find("[7/7]"), std::string::npos) << loud.err;
  EXPECT_NE(loud.err.find("datasets/s"), std::string::npos) << loud.err;
  EXPECT_EQ(ReadFile(dir + "/a.jsonl"), ReadFile(dir + "/b.jsonl"));
  // design-track: the bar only with --progress (drawn from the start).
  const std::string design =
      "design-track --trials=4 --sides_m=1 --methods=umbmark";
  EXPECT_EQ(RunOdocal(design).err.find("design-track ["), std::string::npos);
  EXPECT_NE(RunOdocal(design + " --progress").err.find("design-track ["),
            std::string::npos);
}

TEST_F(BatchResumeTest, ProgressWhenStderrIsATerminal) {
  // script(1) gives the command a pseudo-terminal; skipped without it.
  std::string err;
  if (RunScript("command -v script >/dev/null", &err) != 0) {
    GTEST_SKIP() << "script(1) not installed";
  }
  const std::string dir = MakeTempDir("tty");
  const std::string log = dir + "/tty.log";
  ASSERT_EQ(RunScript("script -qec " +
                          ShellQuote("\"$ODOCAL\" " + Batch(dir + "/a.jsonl") +
                                     " >/dev/null") +
                          " " + ShellQuote(log) + " >/dev/null; true",
                      &err),
            0)
      << err;
  EXPECT_NE(ReadFile(log).find("[7/7]"), std::string::npos) << ReadFile(log);
}

}  // namespace
}  // namespace odocal::testing
