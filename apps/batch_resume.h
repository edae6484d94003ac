// --resume of odocal batch: which lines of a previous output can be kept.
#ifndef ODOCAL_APPS_BATCH_RESUME_H_
#define ODOCAL_APPS_BATCH_RESUME_H_

#include <string>
#include <vector>

namespace odocal::apps {

// Reads the previous output 'path' (absent: nothing kept) and keeps its
// leading lines that are complete (end with a newline), parse as JSON and
// name the dataset at their position in 'inputs' ("input" of a result line,
// "dataset" of an error line); stops at the first that does not. Returns
// false with 'error' only when the file exists but cannot be read.
bool ReadResumableLines(const std::string& path,
                        const std::vector<std::string>& inputs,
                        std::vector<std::string>* kept,
                        std::string* error);

// True for an error line ({"dataset": ..., "error": ...}).
bool IsErrorLine(const std::string& line);

}  // namespace odocal::apps

#endif  // ODOCAL_APPS_BATCH_RESUME_H_
