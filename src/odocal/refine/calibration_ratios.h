// The check of the calibration a validation applies (odocal/validation.h):
// E_b, E_d and E_s each within [kMinCalibrationRatio, kMaxCalibrationRatio].
#ifndef ODOCAL_REFINE_CALIBRATION_RATIOS_H_
#define ODOCAL_REFINE_CALIBRATION_RATIOS_H_

#include <string>

#include "odocal/types.h"

namespace odocal::internal {

// False, and 'error' ("calibration: E_b: 7 is outside [0.2, 5]") when a
// ratio of 'errors' is outside the range or not finite.
bool CheckCalibrationRatios(const ErrorParams& errors, std::string* error);

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_CALIBRATION_RATIOS_H_
