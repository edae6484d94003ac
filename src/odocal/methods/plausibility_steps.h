// The encoder-step checks of CheckPlausibility (plausibility.h), and the
// parts of the findings' messages that all checks share.
//
// Units & frames: counts, seconds, metres (of wheel arc), metres per second.
#ifndef ODOCAL_METHODS_PLAUSIBILITY_STEPS_H_
#define ODOCAL_METHODS_PLAUSIBILITY_STEPS_H_

#include <string>

#include "odocal/dataset.h"
#include "odocal/methods/plausibility.h"

namespace odocal::internal {

// Three significant digits ("%.3g"), for the findings.
std::string FindingNumber(double value);

// "run <id>": how a finding names its run.
std::string RunLabel(const DatasetRun& run);

// Steps of 'run's encoder log beyond kMaxWheelSpeed_mps (fatal: a counter
// wrap or a corrupt row, with the counter width that explains it) and far
// beyond the log's median moving speed (warning), and a time that does not
// increase (fatal). 'run' has at least 2 samples.
void CheckEncoderSteps(const Dataset& dataset,
                       const DatasetRun& run,
                       PlausibilityFindings* findings);

}  // namespace odocal::internal

#endif  // ODOCAL_METHODS_PLAUSIBILITY_STEPS_H_
