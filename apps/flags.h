// A small per-command flag parser. Each command declares exactly the flags it
// takes, so that an unknown flag is a usage error (exit 2) rather than being
// accepted because another command registered it (which a process-wide
// gflags registry would do). Syntax: --name=value, --name value, --bool_flag,
// --nobool_flag, --bool_flag=true|false; "--" ends the flags.
#ifndef ODOCAL_APPS_FLAGS_H_
#define ODOCAL_APPS_FLAGS_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "odocal/types.h"

namespace odocal::apps {

class FlagSet {
 public:
  enum class ParseResult { kOk, kHelp, kUsageError };

  // 'usage' is the synopsis after "odocal", e.g. "calibrate DATASET [flags]".
  FlagSet(std::string usage, std::string description);

  void AddString(const std::string& name,
                 std::string* value,
                 const std::string& help);
  void AddDouble(const std::string& name,
                 double* value,
                 const std::string& help);
  void AddInt(const std::string& name, int* value, const std::string& help);
  void AddUint64(const std::string& name,
                 uint64_t* value,
                 const std::string& help);
  void AddBool(const std::string& name, bool* value, const std::string& help);

  // Parses argv[1..argc) (argv[0] is the command name). Non-flag arguments
  // are appended to 'positionals'. On kUsageError a one-line message and the
  // usage are printed to stderr; on kHelp the help is printed to stdout.
  ParseResult Parse(int argc,
                    char** argv,
                    std::vector<std::string>* positionals);

  // Parse() for a command's entry point: returns true when the command should
  // go on; otherwise false with 'exit_code' set (kExitOk after --help,
  // kExitUsage after a usage error).
  bool ParseOrExit(int argc,
                   char** argv,
                   std::vector<std::string>* positionals,
                   int* exit_code);

  bool WasSet(const std::string& name) const;
  std::string Help() const;
  // Prints "odocal: <message>" and the usage line to stderr.
  void PrintUsageError(const std::string& message) const;

 private:
  struct Flag {
    std::string name;
    std::string type;  // For the help text.
    std::string help;
    std::string default_value;
    bool is_bool = false;
    bool set = false;
    std::function<bool(const std::string&)> assign;
  };
  Flag* Find(const std::string& name);

  std::string usage_;
  std::string description_;
  std::vector<Flag> flags_;
};

// The nominal robot and motion flags that simulate and design-track share:
// --wheel_diameter_m (both wheels; applied by ApplyWheelDiameter after
// parsing), --wheelbase_m, --counts_per_rev, --speed_mps, --dt_s.
struct RobotFlags {
  double wheel_diameter_m = 0.0;
  RobotParams* robot = nullptr;
  double* speed_mps = nullptr;
  double* dt_s = nullptr;

  // Sets both wheel diameters of 'robot' to wheel_diameter_m.
  void ApplyWheelDiameter() const;
};
// Registers the flags on 'flags'; 'robot_flags' must outlive the parsing.
void AddRobotFlags(FlagSet* flags, RobotFlags* robot_flags);

}  // namespace odocal::apps

#endif  // ODOCAL_APPS_FLAGS_H_
