// The one way odocal reports invalid input (the error contract of
// include/odocal/odocal.h): set the message when the caller asked for one,
// and return false.
#ifndef ODOCAL_UTIL_FAIL_H_
#define ODOCAL_UTIL_FAIL_H_

#include <string>

namespace odocal::internal {

// Sets '*error' to 'message' unless 'error' is null; returns false.
inline bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

}  // namespace odocal::internal

#endif  // ODOCAL_UTIL_FAIL_H_
