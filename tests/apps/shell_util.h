// Shell scripts around the odocal binary, for the cases RunOdocal cannot
// express (redirecting stdout to /dev/full, a background job and a signal).
#ifndef ODOCAL_TESTS_APPS_SHELL_UTIL_H_
#define ODOCAL_TESTS_APPS_SHELL_UTIL_H_

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "test_util/cli.h"

namespace odocal::testing {

// The odocal binary: build/odocal beside build/tests/<part>_test.
inline std::string OdocalBinary() {
  char buffer[4096];
  const ssize_t size = ::readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  std::string self(buffer, size > 0 ? static_cast<size_t>(size) : 0);
  return self.substr(0, self.rfind('/')) + "/../odocal";
}

// Runs 'script' with sh, where $ODOCAL is the quoted binary; returns the
// exit status of the script (128 + signal when a signal ended it) and
// stderr in 'err'.
inline int RunScript(const std::string& script, std::string* err) {
  const std::string dir = MakeTempDir("script");
  const std::string command = "ODOCAL=" + ShellQuote(OdocalBinary()) +
                              "; export ODOCAL; (" + script + ") 2>" +
                              ShellQuote(dir + "/stderr") + " </dev/null";
  const int status = std::system(command.c_str());
  if (err != nullptr) *err = ReadFile(dir + "/stderr");
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace odocal::testing

#endif  // ODOCAL_TESTS_APPS_SHELL_UTIL_H_
