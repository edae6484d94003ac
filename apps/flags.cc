#include "apps/flags.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "apps/exit_codes.h"

namespace odocal::apps {
namespace {

bool ParseDouble(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double parsed = std::strtod(text.c_str(), &end);
  if (*end != '\0' || errno == ERANGE || !std::isfinite(parsed)) return false;
  *value = parsed;
  return true;
}

bool ParseInt64(const std::string& text, long long* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long parsed = std::strtoll(text.c_str(), &end, 10);
  if (*end != '\0' || errno == ERANGE) return false;
  *value = parsed;
  return true;
}

// A default value for the help text: the shortest "%.15g" form, which hides
// binary noise such as 0.80000000000000004.
std::string ShortNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.15g", value);
  return buffer;
}

}  // namespace

FlagSet::FlagSet(std::string usage, std::string description)
    : usage_(std::move(usage)), description_(std::move(description)) {
  flags_.push_back(
      {"help", "", "show this help", "", true, false, [](const std::string&) {
         return true;
       }});
}

void FlagSet::AddString(const std::string& name,
                        std::string* value,
                        const std::string& help) {
  flags_.push_back({name,
                    "STRING",
                    help,
                    *value,
                    false,
                    false,
                    [value](const std::string& text) {
                      *value = text;
                      return true;
                    }});
}

void FlagSet::AddDouble(const std::string& name,
                        double* value,
                        const std::string& help) {
  flags_.push_back(
      {name,
       "NUMBER",
       help,
       ShortNumber(*value),
       false,
       false,
       [value](const std::string& text) { return ParseDouble(text, value); }});
}

void FlagSet::AddInt(const std::string& name,
                     int* value,
                     const std::string& help) {
  flags_.push_back({name,
                    "INT",
                    help,
                    std::to_string(*value),
                    false,
                    false,
                    [value](const std::string& text) {
                      long long parsed = 0;
                      if (!ParseInt64(text, &parsed) || parsed < INT32_MIN ||
                          parsed > INT32_MAX) {
                        return false;
                      }
                      *value = static_cast<int>(parsed);
                      return true;
                    }});
}

void FlagSet::AddUint64(const std::string& name,
                        uint64_t* value,
                        const std::string& help) {
  flags_.push_back({name,
                    "UINT",
                    help,
                    std::to_string(*value),
                    false,
                    false,
                    [value](const std::string& text) {
                      long long parsed = 0;
                      if (!ParseInt64(text, &parsed) || parsed < 0) {
                        return false;
                      }
                      *value = static_cast<uint64_t>(parsed);
                      return true;
                    }});
}

void FlagSet::AddBool(const std::string& name,
                      bool* value,
                      const std::string& help) {
  flags_.push_back({name,
                    "",
                    help,
                    *value ? "true" : "false",
                    true,
                    false,
                    [value](const std::string& text) {
                      if (text == "true" || text == "1") {
                        *value = true;
                      } else if (text == "false" || text == "0") {
                        *value = false;
                      } else {
                        return false;
                      }
                      return true;
                    }});
}

FlagSet::Flag* FlagSet::Find(const std::string& name) {
  for (Flag& flag : flags_) {
    if (flag.name == name) return &flag;
  }
  return nullptr;
}

bool FlagSet::WasSet(const std::string& name) const {
  for (const Flag& flag : flags_) {
    if (flag.name == name) return flag.set;
  }
  return false;
}

FlagSet::ParseResult FlagSet::Parse(int argc,
                                    char** argv,
                                    std::vector<std::string>* positionals) {
  bool flags_done = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (flags_done || arg.size() < 2 || arg.compare(0, 2, "--") != 0) {
      if (!flags_done && arg.size() > 1 && arg[0] == '-') {
        PrintUsageError("unknown flag " + arg);
        return ParseResult::kUsageError;
      }
      positionals->push_back(arg);
      continue;
    }
    if (arg == "--") {
      flags_done = true;
      continue;
    }
    std::string name = arg.substr(2);
    std::string value;
    bool has_value = false;
    const size_t eq = name.find('=');
    if (eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_value = true;
    }
    Flag* flag = Find(name);
    if (flag == nullptr && !has_value && name.compare(0, 2, "no") == 0) {
      Flag* negated = Find(name.substr(2));
      if (negated != nullptr && negated->is_bool) {
        flag = negated;
        value = "false";
        has_value = true;
      }
    }
    if (flag == nullptr) {
      PrintUsageError("unknown flag --" + name);
      return ParseResult::kUsageError;
    }
    if (flag->name == "help") {
      std::cout << Help();
      return ParseResult::kHelp;
    }
    if (!has_value) {
      if (flag->is_bool) {
        value = "true";
      } else if (i + 1 < argc) {
        value = argv[++i];
      } else {
        PrintUsageError("--" + name + " needs a value");
        return ParseResult::kUsageError;
      }
    }
    if (!flag->assign(value)) {
      PrintUsageError(
          "--" + name + ": invalid value \"" + value + "\"" +
          (flag->type.empty() ? "" : " (expected " + flag->type + ")"));
      return ParseResult::kUsageError;
    }
    flag->set = true;
  }
  return ParseResult::kOk;
}

bool FlagSet::ParseOrExit(int argc,
                          char** argv,
                          std::vector<std::string>* positionals,
                          int* exit_code) {
  switch (Parse(argc, argv, positionals)) {
    case ParseResult::kOk:
      return true;
    case ParseResult::kHelp:
      *exit_code = kExitOk;
      return false;
    case ParseResult::kUsageError:
      break;
  }
  *exit_code = kExitUsage;
  return false;
}

std::string FlagSet::Help() const {
  std::ostringstream out;
  out << "usage: odocal " << usage_ << "\n\n" << description_ << "\n\nflags:\n";
  for (const Flag& flag : flags_) {
    std::string left = "  --" + flag.name;
    if (!flag.type.empty()) left += "=" + flag.type;
    out << left;
    if (left.size() < 30) {
      out << std::string(30 - left.size(), ' ');
    } else {
      out << "\n" << std::string(30, ' ');
    }
    out << flag.help;
    if (!flag.default_value.empty() && flag.name != "help") {
      out << " (default: " << flag.default_value << ")";
    }
    out << "\n";
  }
  return out.str();
}

void FlagSet::PrintUsageError(const std::string& message) const {
  std::cerr << "odocal: " << message << "\nusage: odocal " << usage_
            << "\n(see: odocal " << usage_.substr(0, usage_.find(' '))
            << " --help)\n";
}

void RobotFlags::ApplyWheelDiameter() const {
  robot->wheel_diameter_left_m = wheel_diameter_m;
  robot->wheel_diameter_right_m = wheel_diameter_m;
}

void AddRobotFlags(FlagSet* flags, RobotFlags* robot_flags) {
  robot_flags->wheel_diameter_m = robot_flags->robot->wheel_diameter_left_m;
  flags->AddDouble("wheel_diameter_m",
                   &robot_flags->wheel_diameter_m,
                   "nominal wheel diameter, m");
  flags->AddDouble(
      "wheelbase_m", &robot_flags->robot->wheelbase_m, "nominal wheelbase, m");
  flags->AddDouble("counts_per_rev",
                   &robot_flags->robot->counts_per_rev,
                   "encoder counts per wheel revolution (may be fractional)");
  flags->AddDouble("speed_mps", robot_flags->speed_mps, "wheel speed, m/s");
  flags->AddDouble("dt_s", robot_flags->dt_s, "sample period, s");
}

}  // namespace odocal::apps
