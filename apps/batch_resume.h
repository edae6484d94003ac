// --resume of odocal batch: which lines of a previous output can be kept.
// Every line batch writes ends with "resume": {"options": F, "input": I}:
// F fingerprints what the line depends on besides its input (the odocal
// version, the method and refinement flags, --allow_outside, the content of
// --config), I the input as it was read (each file's name, size and
// modification time). A line is kept only when both match what this run
// would write and it is a complete line of this format.
#ifndef ODOCAL_APPS_BATCH_RESUME_H_
#define ODOCAL_APPS_BATCH_RESUME_H_

#include <string>
#include <vector>

namespace odocal::apps {

// The fingerprint of this command line's options (16 hex digits): kVersion,
// the value of every flag of MethodFlagNames() but --v, --allow_outside and
// the bytes of --config (when given).
std::string OptionsFingerprint();

// The fingerprint of an input (16 hex digits): for a file its size and
// modification time (ns); for a directory the same of every regular file
// under it (to depth 3), with their relative names. "" when it is missing.
std::string InputFingerprint(const std::string& path);

// 'line' (a JSON object) with ,"resume":{"options":...,"input":...} before
// its closing brace.
std::string WithResumeKey(const std::string& line,
                          const std::string& options,
                          const std::string& input);

// Reads the previous output 'path' (absent: nothing kept) and keeps its
// leading lines that are complete (end with a newline) and that this run
// would write for the input at their position in 'inputs': the "resume"
// fingerprints equal 'options' and InputFingerprint of that input, and the
// line is a whole result (format odocal-result/1 of this version, "input"
// the path, every estimate usable) or a whole error line ("input",
// "dataset", "error"). Stops at the first line that is not. Returns false
// with 'error' only when the file exists but cannot be read.
bool ReadResumableLines(const std::string& path,
                        const std::vector<std::string>& inputs,
                        const std::string& options,
                        std::vector<std::string>* kept,
                        std::string* error);

// True for an error line ({"input": ..., "dataset": ..., "error": ...}).
bool IsErrorLine(const std::string& line);

}  // namespace odocal::apps

#endif  // ODOCAL_APPS_BATCH_RESUME_H_
