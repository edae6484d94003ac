// Checks of user-controlled inputs shared by the track-design files: each
// returns false and fills 'error' (which may be null) with a one-line
// message.
#ifndef ODOCAL_DESIGN_INPUT_CHECKS_H_
#define ODOCAL_DESIGN_INPUT_CHECKS_H_

#include <string>

#include "odocal/types.h"
#include "odocal/util/fail.h"  // Fail, used by every design file.

namespace odocal::internal {

bool IsPositiveFinite(double value);

// The inputs of one driven square: the nominal robot, the true errors, and
// the side, speed and sample period, each positive and finite. 'what'
// prefixes the messages ("crlb", "validation").
bool CheckSquareInputs(const std::string& what,
                       const RobotParams& nominal,
                       const ErrorParams& truth,
                       double side_m,
                       double speed_mps,
                       double dt_s,
                       std::string* error);

}  // namespace odocal::internal

#endif  // ODOCAL_DESIGN_INPUT_CHECKS_H_
