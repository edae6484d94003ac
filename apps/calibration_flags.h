// The method flags shared by the commands that calibrate (`calibrate`,
// `batch`), so that both accept the same options with the same meaning.
#ifndef ODOCAL_APPS_CALIBRATION_FLAGS_H_
#define ODOCAL_APPS_CALIBRATION_FLAGS_H_

#include <string>

#include "apps/flags.h"
#include "odocal/calibration.h"

namespace odocal::apps {

struct MethodFlags {
  std::string methods;  // --methods=LIST
};

// Registers --methods on 'flags'.
void AddMethodFlags(FlagSet* flags, MethodFlags* values);

// Fills options->methods from the parsed flags (unset: empty = every method
// the dataset supports). Returns false and sets 'error' to a message that
// starts with the flag name ("--methods: unknown method ...") on bad input.
bool ApplyMethodFlags(const FlagSet& flags,
                      const MethodFlags& values,
                      CalibrationOptions* options,
                      std::string* error);

}  // namespace odocal::apps

#endif  // ODOCAL_APPS_CALIBRATION_FLAGS_H_
