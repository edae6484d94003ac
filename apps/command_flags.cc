#include "apps/command_flags.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "apps/exit_codes.h"
#include "gflags/gflags.h"

namespace odocal::apps {
namespace {

bool Accepts(const CommandSpec& spec, const std::string& name) {
  return std::find(spec.flags.begin(), spec.flags.end(), name) !=
         spec.flags.end();
}

bool IsBool(const std::string& name) {
  gflags::CommandLineFlagInfo info;
  return gflags::GetCommandLineFlagInfo(name.c_str(), &info) &&
         info.type == "bool";
}

// The placeholder of a flag's value in the help text.
std::string TypeName(const std::string& gflags_type) {
  if (gflags_type == "double") return "NUMBER";
  if (gflags_type == "string") return "STRING";
  if (gflags_type == "bool") return "BOOL";
  return "INT";
}

// gflags prints doubles with 17 digits (0.80000000000000004); the help shows
// the shortest text that reads back to the same double.
std::string ReadableDefault(const gflags::CommandLineFlagInfo& info) {
  if (info.type != "double") return info.default_value;
  const double value = std::strtod(info.default_value.c_str(), nullptr);
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

// Splits "--name=value" / "-name=value" into name and value; 'has_value' is
// false for "--name".
void SplitFlag(const std::string& arg,
               std::string* name,
               std::string* value,
               bool* has_value) {
  const size_t dashes = arg.compare(0, 2, "--") == 0 ? 2 : 1;
  const size_t equals = arg.find('=');
  *has_value = equals != std::string::npos;
  *name = arg.substr(dashes, *has_value ? equals - dashes : std::string::npos);
  *value = *has_value ? arg.substr(equals + 1) : "";
}

// Why 'name' is not a flag of 'spec', as a usage error.
std::string NotAccepted(const CommandSpec& spec, const std::string& name) {
  const std::string command = spec.usage.substr(0, spec.usage.find(' '));
  gflags::CommandLineFlagInfo info;
  if (gflags::GetCommandLineFlagInfo(name.c_str(), &info)) {
    return "--" + name + " is not a flag of " + command + " ('odocal " +
           command + " --help' lists its flags)";
  }
  return "unknown flag --" + name + " ('odocal " + command +
         " --help' lists its flags)";
}

}  // namespace

bool ParseCommandLine(const CommandSpec& spec,
                      int argc,
                      char** argv,
                      std::vector<std::string>* positionals,
                      int* exit_code) {
  *exit_code = kExitOk;
  const auto usage_error = [&](const std::string& message) {
    PrintUsageError(spec, message);
    *exit_code = kExitUsage;
    return false;
  };
  for (const auto& [name, value] : spec.defaults) {
    gflags::SetCommandLineOptionWithMode(
        name.c_str(), value.c_str(), gflags::SET_FLAGS_DEFAULT);
  }
  bool flags_ended = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (flags_ended || arg.size() < 2 || arg[0] != '-') {
      positionals->push_back(arg);
      continue;
    }
    if (arg == "--") {
      flags_ended = true;
      continue;
    }
    if (arg == "--help" || arg == "-h" || arg == "-help") {
      std::cout << CommandHelp(spec);
      return false;
    }
    std::string name, value;
    bool has_value = false;
    SplitFlag(arg, &name, &value, &has_value);
    if (!has_value && name.rfind("no", 0) == 0 &&
        Accepts(spec, name.substr(2)) && IsBool(name.substr(2))) {
      name = name.substr(2);
      value = "false";
      has_value = true;
    }
    if (!Accepts(spec, name)) return usage_error(NotAccepted(spec, name));
    if (!has_value) {
      if (IsBool(name)) {
        value = "true";
      } else if (i + 1 < argc) {
        value = argv[++i];
      } else {
        return usage_error("--" + name + " needs a value");
      }
    }
    if (gflags::SetCommandLineOption(name.c_str(), value.c_str()).empty()) {
      gflags::CommandLineFlagInfo info;
      gflags::GetCommandLineFlagInfo(name.c_str(), &info);
      return usage_error("--" + name + ": bad value \"" + value +
                         "\" (expected " + TypeName(info.type) + ")");
    }
  }
  return true;
}

bool ParseFlagsOnly(const CommandSpec& spec,
                    int argc,
                    char** argv,
                    int* exit_code) {
  std::vector<std::string> positionals;
  if (!ParseCommandLine(spec, argc, argv, &positionals, exit_code)) {
    return false;
  }
  if (!positionals.empty()) {
    PrintUsageError(spec, "unexpected argument '" + positionals[0] + "'");
    *exit_code = kExitUsage;
    return false;
  }
  return true;
}

bool ParseOneArgument(const CommandSpec& spec,
                      int argc,
                      char** argv,
                      const std::string& name,
                      std::string* argument,
                      int* exit_code) {
  std::vector<std::string> positionals;
  if (!ParseCommandLine(spec, argc, argv, &positionals, exit_code)) {
    return false;
  }
  if (positionals.size() != 1) {
    PrintUsageError(spec,
                    positionals.empty()
                        ? name + " is required"
                        : "unexpected argument '" + positionals[1] + "'");
    *exit_code = kExitUsage;
    return false;
  }
  *argument = positionals[0];
  return true;
}

std::string CommandHelp(const CommandSpec& spec) {
  std::ostringstream out;
  out << "usage: odocal " << spec.usage << "\n\n"
      << spec.description << "\n\nflags:\n";
  out << "  --help                      show this help\n";
  for (const std::string& name : spec.flags) {
    gflags::CommandLineFlagInfo info;
    if (!gflags::GetCommandLineFlagInfo(name.c_str(), &info)) continue;
    std::string left = "--" + name;
    if (info.type != "bool") left += "=" + TypeName(info.type);
    out << "  " << left
        << std::string(left.size() < 28 ? 28 - left.size() : 1, ' ')
        << info.description;
    const std::string default_value = ReadableDefault(info);
    if (!default_value.empty()) out << " (default: " << default_value << ")";
    out << "\n";
  }
  return out.str();
}

bool FlagWasSet(const std::string& name) {
  gflags::CommandLineFlagInfo info;
  return gflags::GetCommandLineFlagInfo(name.c_str(), &info) &&
         !info.is_default;
}

void PrintUsageError(const CommandSpec& spec, const std::string& message) {
  std::cerr << "odocal: " << message << "\nusage: odocal " << spec.usage
            << "\n";
}

}  // namespace odocal::apps
