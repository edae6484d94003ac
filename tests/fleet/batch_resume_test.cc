// The --resume rule of the library (batch_resume.cc) on lines written by
// hand, and on the lines the batch engine writes.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "fleet/simulated_dataset.h"
#include "gtest/gtest.h"
#include "odocal/batch.h"
#include "odocal/dataset.h"
#include "odocal/version.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using testing::MakeTempDir;
using testing::SimulateSquare;

// FNV-1a, 64 bits, from its definition (offset basis and prime of the
// published algorithm), over the bytes of 'fields', each followed by 0xff.
std::string ReferenceFnv(const std::vector<std::string>& fields) {
  uint64_t hash = 0xcbf29ce484222325ULL;
  for (const std::string& field : fields) {
    for (const unsigned char c : field + "\xff") {
      hash = (hash ^ c) * 0x100000001b3ULL;
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", (unsigned long long)hash);
  return hex;
}

// The reference against FNV-1a's published test vectors (without the
// separator byte): "" and "a".
uint64_t PlainFnv(const std::string& text) {
  uint64_t hash = 0xcbf29ce484222325ULL;
  for (const unsigned char c : text) hash = (hash ^ c) * 0x100000001b3ULL;
  return hash;
}

TEST(ResumeFingerprints, AreFnv1aOfTheDocumentedFields) {
  ASSERT_EQ(PlainFnv(""), 0xcbf29ce484222325ULL);
  ASSERT_EQ(PlainFnv("a"), 0xaf63dc4c8601ec8cULL);
  const std::vector<std::string> settings = {"methods=umbmark", "loss=huber"};
  EXPECT_EQ(ResumeOptionsFingerprint(settings),
            ReferenceFnv({std::string("odocal ") + kVersion,
                          "methods=umbmark",
                          "loss=huber"}));
  EXPECT_NE(ResumeOptionsFingerprint({"methods=umbmark", "loss=cauchy"}),
            ResumeOptionsFingerprint(settings));
  // A file: its size and modification time in ns.
  const std::string dir = MakeTempDir("resume-fingerprint");
  const std::string file = dir + "/run.bag";
  std::ofstream(file) << "12345";
  struct stat info;
  ASSERT_EQ(::stat(file.c_str(), &info), 0);
  const std::string mtime_ns = std::to_string(
      int64_t(info.st_mtim.tv_sec) * 1000000000 + info.st_mtim.tv_nsec);
  EXPECT_EQ(ResumeInputFingerprint(file), ReferenceFnv({"5 " + mtime_ns}));
  // A directory: "directory", then "<relative name> <size> <mtime>" of each
  // file in name order.
  EXPECT_EQ(ResumeInputFingerprint(dir),
            ReferenceFnv({"directory", "run.bag 5 " + mtime_ns}));
  EXPECT_EQ(ResumeInputFingerprint(dir + "/missing"), "");
  std::ofstream(file, std::ios::app) << "6";  // Another size.
  EXPECT_NE(ResumeInputFingerprint(file), ReferenceFnv({"5 " + mtime_ns}));
}

// "size mtime_ns" of 'path' (stat: a link followed).
std::string Identity(const std::string& path) {
  struct stat info;
  EXPECT_EQ(::stat(path.c_str(), &info), 0) << path;
  return std::to_string(info.st_size) + " " +
         std::to_string(int64_t(info.st_mtim.tv_sec) * 1000000000 +
                        info.st_mtim.tv_nsec);
}

// A directory's fingerprint as batch.h documents it: every regular file to
// depth 3 (the entries of a directory at depth 3 count for nothing), under
// its relative name, in name order; a link to a file counts as that file, a
// link to a directory is not followed, a FIFO and a directory are no files.
TEST(ResumeFingerprints, TakeTheRegularFilesToDepthThreeInNameOrder) {
  const std::string dir = MakeTempDir("resume-tree");
  mkdir((dir + "/b").c_str(), 0700);
  mkdir((dir + "/b/c").c_str(), 0700);
  mkdir((dir + "/b/c/d").c_str(), 0700);
  std::ofstream(dir + "/z.csv") << "1";
  std::ofstream(dir + "/b/y.csv") << "22";
  std::ofstream(dir + "/b/c/x.csv") << "333";
  std::ofstream(dir + "/b/c/d/deep.csv") << "4444";  // Depth 3: not counted.
  ASSERT_EQ(symlink("z.csv", (dir + "/a-link").c_str()), 0);
  ASSERT_EQ(symlink("b", (dir + "/b-link").c_str()), 0);  // Not followed.
  ASSERT_EQ(mkfifo((dir + "/fifo").c_str(), 0600), 0);
  EXPECT_EQ(ResumeInputFingerprint(dir),
            ReferenceFnv({"directory",
                          "a-link " + Identity(dir + "/z.csv"),
                          "b/c/x.csv " + Identity(dir + "/b/c/x.csv"),
                          "b/y.csv " + Identity(dir + "/b/y.csv"),
                          "z.csv " + Identity(dir + "/z.csv")}));
  // The same through a trailing slash and through a link to the directory.
  EXPECT_EQ(ResumeInputFingerprint(dir + "/"), ResumeInputFingerprint(dir));
  EXPECT_EQ(ResumeInputFingerprint(dir + "/b-link"),
            ReferenceFnv({"directory",
                          "c/d/deep.csv " + Identity(dir + "/b/c/d/deep.csv"),
                          "c/x.csv " + Identity(dir + "/b/c/x.csv"),
                          "y.csv " + Identity(dir + "/b/y.csv")}));
  // A FIFO is no input file: "" at once, not a read that blocks.
  EXPECT_EQ(ResumeInputFingerprint(dir + "/fifo"), "");
}

TEST(WithResumeKey, GoesBeforeTheClosingBrace) {
  EXPECT_EQ(WithResumeKey(R"({"input":"a","error":"b"})", "f1", "f2"),
            R"({"input":"a","error":"b","resume":{"options":"f1",)"
            R"("input":"f2"}})");
  EXPECT_EQ(WithResumeKey("no object", "f1", "f2"), "no object");
}

class ReadResumableLinesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = MakeTempDir("resume-lines");
    std::ofstream(dir_ + "/a.bag") << "a bag";
    inputs_ = {dir_ + "/a.bag", dir_ + "/missing", dir_ + "/a.bag"};
  }

  // A success line as batch writes it, by hand: the keys IsResultLine
  // requires and every estimate usable.
  std::string ResultLine(const std::string& input,
                         const std::string& usable = "true") const {
    return std::string(R"({"format":"odocal-result/1","odocal_version":")") +
           kVersion + R"(","input":")" + input +
           R"(","dataset":"a","nominal":{},"experiment":"umbmark",)"
           R"("runs":{},"estimates":{"umbmark":{"E_b":1.01,"usable":)" +
           usable + R"(}},"ros_method":"umbmark","resume":{"options":")" +
           kOptions + R"(","input":")" + ResumeInputFingerprint(input) +
           R"("}})";
  }
  std::string ErrorLine(const std::string& input) const {
    return R"({"input":")" + input +
           R"(","dataset":"missing","error":"no such file",)"
           R"("resume":{"options":")" +
           kOptions + R"(","input":""}})";
  }

  // The lines ReadResumableLines keeps of 'text'.
  std::vector<std::string> Kept(const std::string& text) const {
    const std::string path = dir_ + "/previous.jsonl";
    std::ofstream(path, std::ios::binary) << text;
    std::vector<std::string> kept;
    std::string error;
    EXPECT_TRUE(ReadResumableLines(path, inputs_, kOptions, &kept, &error))
        << error;
    return kept;
  }

  static constexpr const char* kOptions = "00112233aabbccdd";
  std::string dir_;
  std::vector<std::string> inputs_;
};

TEST_F(ReadResumableLinesTest, KeepsTheLeadingLinesAFreshRunWouldWrite) {
  const std::string a = ResultLine(inputs_[0]);
  const std::string missing = ErrorLine(inputs_[1]);
  const std::string all = a + "\n" + missing + "\n" + a + "\n";
  EXPECT_EQ(Kept(all), (std::vector<std::string>{a, missing, a}));
  // Lines beyond the inputs are not kept; a line without its newline (cut
  // short) neither.
  EXPECT_EQ(Kept(all + a + "\n").size(), 3u);
  EXPECT_EQ(Kept(a + "\n" + missing).size(), 1u);
  // A missing previous output: nothing kept, no error.
  std::vector<std::string> kept = {"stale"};
  EXPECT_TRUE(ReadResumableLines(
      dir_ + "/none.jsonl", inputs_, kOptions, &kept, nullptr));
  EXPECT_TRUE(kept.empty());
}

TEST_F(ReadResumableLinesTest, StopsAtTheFirstLineAFreshRunWouldNotWrite) {
  const std::string a = ResultLine(inputs_[0]);
  const std::string missing = ErrorLine(inputs_[1]);
  const auto kept_with_second = [&](const std::string& second) {
    return Kept(a + "\n" + second + "\n" + a + "\n").size();
  };
  const auto replaced =
      [](std::string line, const std::string& from, const std::string& to) {
        return line.replace(line.find(from), from.size(), to);
      };
  // Each variant of the second line is what no fresh run writes: only the
  // first line is kept.
  const std::string wrong_options = replaced(missing, kOptions, "ffff");
  const std::string extra_key =
      replaced(missing, R"("error")", R"("x":1,"error")");
  const std::string other_input = ResultLine(inputs_[0]);  // Not 'missing'.
  const std::string unusable =
      replaced(ResultLine(inputs_[1]), R"("usable":true)", R"("usable":false)");
  const std::string three_keys =
      replaced(missing, R"("input":""})", R"("input":"","x":1})");
  const std::string bare = R"({"input":")" + inputs_[1] + R"("})";
  const std::string not_json = "{\"input\": ";
  for (const std::string& second : {wrong_options,
                                    extra_key,
                                    other_input,
                                    unusable,
                                    three_keys,
                                    bare,
                                    not_json}) {
    EXPECT_EQ(kept_with_second(second), 1u) << second;
  }
  // An input changed since its line was written: its line and the rest are
  // recomputed.
  std::ofstream(inputs_[0], std::ios::app) << " grown";
  EXPECT_EQ(Kept(a + "\n").size(), 0u);
}

// The lines CalibrateOne writes (with the resume key the front end adds)
// are kept, and an error line counts as one.
TEST(ReadResumableLines, KeepsTheBatchEnginesOwnLines) {
  const std::string dir = MakeTempDir("resume-engine");
  std::string error;
  ASSERT_TRUE(
      WriteDataset(SimulateSquare(1.0, 1.01, 1.005), dir + "/robot", &error))
      << error;
  const std::vector<std::string> inputs = {dir + "/robot", dir + "/missing"};
  const std::string options = ResumeOptionsFingerprint({"methods="});
  std::string text;
  for (const std::string& input : inputs) {
    const BatchItem item = CalibrateOne(input, CalibrationOptions());
    EXPECT_EQ(item.ok, input == inputs[0]) << item.error;
    EXPECT_EQ(IsBatchErrorLine(item.json_line), !item.ok);
    text +=
        WithResumeKey(item.json_line, options, ResumeInputFingerprint(input)) +
        "\n";
  }
  std::ofstream(dir + "/out.jsonl") << text;
  std::vector<std::string> kept;
  ASSERT_TRUE(
      ReadResumableLines(dir + "/out.jsonl", inputs, options, &kept, &error));
  EXPECT_EQ(kept.size(), 2u);
}

}  // namespace
}  // namespace odocal
