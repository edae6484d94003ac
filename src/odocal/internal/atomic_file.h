// Writes a whole file or nothing: the content goes to a temporary file beside
// the target, which is renamed over it only when everything was written.
#ifndef ODOCAL_INTERNAL_ATOMIC_FILE_H_
#define ODOCAL_INTERNAL_ATOMIC_FILE_H_

#include <string>

namespace odocal::internal {

// Returns false and fills 'error' ("<path>: <reason>") when the file cannot
// be written; the target is then left as it was.
bool WriteFileAtomically(const std::string& path, const std::string& content,
                         std::string* error);

// Formats a double so that it reads back to the same value ("%.17g").
std::string FormatDouble(double value);

}  // namespace odocal::internal

#endif  // ODOCAL_INTERNAL_ATOMIC_FILE_H_
