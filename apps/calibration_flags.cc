#include "apps/calibration_flags.h"

#include <string>

namespace odocal::apps {

void AddMethodFlags(FlagSet* flags, MethodFlags* values) {
  flags->AddString("methods",
                   &values->methods,
                   "comma-separated methods to run (default: all that the "
                   "dataset supports)");
}

bool ApplyMethodFlags(const FlagSet& flags,
                      const MethodFlags& values,
                      CalibrationOptions* options,
                      std::string* error) {
  options->methods.clear();
  if (!flags.WasSet("methods")) return true;
  if (!ParseMethodList(values.methods, &options->methods, error)) {
    *error = "--methods: " + *error;
    return false;
  }
  return true;
}

}  // namespace odocal::apps
