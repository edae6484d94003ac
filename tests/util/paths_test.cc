#include "odocal/util/paths.h"

#include <filesystem>
#include <fstream>
#include <string>

#include "gtest/gtest.h"
#include "test_util/cli.h"

namespace odocal::internal {
namespace {

namespace fs = std::filesystem;

// The path guard shared by datasets and bags: each way out of the directory
// is named, and a name that stays inside (also through "a/../b") passes.
TEST(ResolveNamedFile, NamesEachWayOutOfTheDirectory) {
  const std::string root = testing::MakeTempDir("paths");
  const std::string dir = root + "/rec";
  fs::create_directory(dir);
  std::ofstream(root + "/outside.db3") << "x";
  fs::create_symlink(root + "/outside.db3", dir + "/link.db3");
  fs::create_directory(dir + "/a");

  const NamedFile inside = ResolveNamedFile(dir, "a/../r_0.db3");
  EXPECT_TRUE(inside.inside);
  EXPECT_EQ(inside.canonical, Canonical(dir + "/r_0.db3").string());

  const NamedFile up = ResolveNamedFile(dir, "../outside.db3");
  EXPECT_FALSE(up.inside);
  EXPECT_EQ(up.escape, "\"..\"");
  const NamedFile absolute = ResolveNamedFile(dir, root + "/outside.db3");
  EXPECT_FALSE(absolute.inside);
  EXPECT_EQ(absolute.escape, "an absolute path");
  const NamedFile link = ResolveNamedFile(dir, "link.db3");
  EXPECT_FALSE(link.inside);
  EXPECT_EQ(link.escape, "a symbolic link");
  // The directory itself is not a file inside it.
  EXPECT_FALSE(ResolveNamedFile(dir, ".").inside);
}

}  // namespace
}  // namespace odocal::internal
