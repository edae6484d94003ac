// The command line of one odocal command, on gflags. Flags are defined with
// gflags' DEFINE_* macros (shared flags once, in apps/common_flags.cc, so
// that --jobs or --methods mean the same in every command; a command's own
// flags in its own file), with defaults taken from the library's options
// structs. gflags holds one registry for the whole process, so a command
// names the flags it accepts, and ParseCommandLine refuses any other
// registered flag ("--jobs is not a flag of calibrate") as well as unknown
// flags and bad values, all as usage errors (exit 2) naming the flag.
//
// Syntax: --name=value, --name value, -name=value, --bool, --nobool,
// --bool=true|false; "--" ends the flags; "-" alone is a positional
// argument (stdin/stdout). --help and -h print the command's flags only.
#ifndef ODOCAL_APPS_COMMAND_FLAGS_H_
#define ODOCAL_APPS_COMMAND_FLAGS_H_

#include <map>
#include <string>
#include <vector>

namespace odocal::apps {

struct CommandSpec {
  std::string usage;        // After "odocal ": "calibrate DATASET [flags]".
  std::string description;  // One paragraph for --help.
  std::vector<std::string> flags;  // The gflags this command accepts.
  // Flags whose default differs in this command (name -> value), e.g. the
  // true --e_b of design-track; applied as the gflags default before
  // parsing, so that --help shows them.
  std::map<std::string, std::string> defaults;
};

// Parses argv[1..argc) (argv[0] is the command name) against 'spec'.
// Returns true when the command should run, with the non-flag arguments in
// 'positionals'. Otherwise returns false with 'exit_code' set: 0 after
// --help (printed to stdout), 2 after a usage error (one line "odocal:
// <message>" and the usage line on stderr).
bool ParseCommandLine(const CommandSpec& spec,
                      int argc,
                      char** argv,
                      std::vector<std::string>* positionals,
                      int* exit_code);

// ParseCommandLine for a command that takes no positional argument: one is
// a usage error ("unexpected argument 'x'", exit 2).
bool ParseFlagsOnly(const CommandSpec& spec,
                    int argc,
                    char** argv,
                    int* exit_code);

// ParseCommandLine for a command that takes exactly one positional argument,
// 'name' in its messages ("a BAG is required", "unexpected argument 'x'":
// usage errors, exit 2); 'argument' is set when it returns true.
bool ParseOneArgument(const CommandSpec& spec,
                      int argc,
                      char** argv,
                      const std::string& name,
                      std::string* argument,
                      int* exit_code);

// The --help text of 'spec': usage, description and every accepted flag with
// its type, help and default.
std::string CommandHelp(const CommandSpec& spec);

// True when the flag 'name' was given on the command line.
bool FlagWasSet(const std::string& name);

// Prints "odocal: <message>" and the usage line of 'spec' to stderr.
void PrintUsageError(const CommandSpec& spec, const std::string& message);

}  // namespace odocal::apps

#endif  // ODOCAL_APPS_COMMAND_FLAGS_H_
