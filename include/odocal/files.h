// Writes a whole file or nothing: the content goes to a temporary file beside
// the target, which is renamed over it only when everything was written.
#ifndef ODOCAL_FILES_H_
#define ODOCAL_FILES_H_

#include <string>
#include <vector>

namespace odocal {

// Returns false and fills 'error' (may be null; "<path>: <reason>") when the
// file cannot be written; the target is then left as it was.
bool WriteFileAtomically(const std::string& path,
                         const std::string& content,
                         std::string* error);

// Writes several files all or nothing: every content goes to a temporary
// file first; only when all are written are they renamed over their targets.
// On failure the temporaries are removed and no target has changed (short of
// a rename failing after the first one succeeded: rename within a directory
// does not fail on a file just written there).
struct FileContent {
  std::string path;
  std::string content;
};
bool WriteFilesAtomically(const std::vector<FileContent>& files,
                          std::string* error);

// Formats a double with the fewest significant digits that read back to the
// same value (std::to_chars), in printf %g layout with at least 15 digits of
// precision: 0.385 -> "0.385", 10000 -> "10000", 1e-7 -> "1e-07", 4 -> "4".
std::string FormatDouble(double value);

}  // namespace odocal

#endif  // ODOCAL_FILES_H_
