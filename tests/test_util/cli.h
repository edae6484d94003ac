// Runs the odocal binary from tests and captures what it prints.
#ifndef ODOCAL_TESTS_TEST_UTIL_CLI_H_
#define ODOCAL_TESTS_TEST_UTIL_CLI_H_

#include <string>
#include <vector>

namespace odocal::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs "odocal <args>" (args is a shell-quoted argument string).
CliResult RunOdocal(const std::string& args);
// RunOdocal, killed after 'seconds' (coreutils timeout): exit_code 124
// when it did not end in time (a hang is a failure, not a stuck test).
CliResult RunOdocalWithin(int seconds, const std::string& args);

// A fresh empty directory under the test temp dir, named after 'tag'.
std::string MakeTempDir(const std::string& tag);

// The whole content of a file ("" when it cannot be read).
std::string ReadFile(const std::string& path);
bool FileExists(const std::string& path);
// The names in 'dir' without "." and "..", in readdir order ({} when it
// cannot be read).
std::vector<std::string> ListDir(const std::string& dir);

// Single-quotes 'text' for the shell.
std::string ShellQuote(const std::string& text);

}  // namespace odocal::testing

#endif  // ODOCAL_TESTS_TEST_UTIL_CLI_H_
