// --resume of odocal batch: the settings of this command line that its lines
// depend on, fingerprinted by the library (odocal/batch.h, which also reads
// the previous output and decides which lines are kept).
#ifndef ODOCAL_APPS_BATCH_RESUME_H_
#define ODOCAL_APPS_BATCH_RESUME_H_

#include <string>

namespace odocal::apps {

// ResumeOptionsFingerprint of this command line: the value of every flag of
// MethodFlagNames() but --v, --allow_outside and the bytes of --config (when
// given).
std::string OptionsFingerprint();

}  // namespace odocal::apps

#endif  // ODOCAL_APPS_BATCH_RESUME_H_
