// Checks on a command's output paths before any work (docs/cli.md,
// "Outputs"): two outputs may not name the same file, and no output may be
// one of the command's inputs.
#ifndef ODOCAL_APPS_OUTPUT_PATHS_H_
#define ODOCAL_APPS_OUTPUT_PATHS_H_

#include <string>
#include <vector>

#include "odocal/dataset.h"

namespace odocal::apps {

struct OutputPath {
  std::string flag;  // "json" (without dashes).
  std::string path;  // "" when not requested; "-" for stdout.
};

// True when 'a' and 'b' name the same file: both "-", the same normalised
// absolute path, or the same existing inode.
bool SamePath(const std::string& a, const std::string& b);

// Returns false with 'error' ("--json and --report both write to X", "--json
// would overwrite the input X") when two requested outputs share a path or
// an output is one of 'inputs'. A dataset directory among 'inputs' also
// protects its dataset.yaml and the .csv files under it. With 'threads' >
// 1 the inputs are listed and compared in that many contiguous parts on as
// many threads (the calling one among them; batch --jobs: a fleet has
// thousands of input files, a stat or two each); the result and the message
// (the first input in order that matches) are the same.
bool CheckOutputPaths(const std::vector<OutputPath>& outputs,
                      const std::vector<std::string>& inputs,
                      std::string* error,
                      int threads = 1);

// Returns false with 'error' when 'out' cannot take a dataset directory
// (simulate --out, import --out): "-" or a stream path (a dataset is a
// directory of files), an existing path that is no directory, or a
// directory that holds one of 'inputs' (the config, the ends file, the bag:
// writing the dataset would overwrite them).
bool CheckDatasetOutput(const std::string& out,
                        const std::vector<std::string>& inputs,
                        std::string* error);

// Writes 'dataset' as the directory 'out', creating its parents, whole or
// not at all: into a new directory "<out>.tmp.XXXXXX" beside it, then
// renamed onto 'out' (an existing 'out' is exchanged with it atomically and
// removed), so two writers never mix and a stop signal leaves 'out' as it
// was. An existing 'out' is replaced only when it is empty or holds an
// odocal dataset (dataset.yaml, *.csv) and nothing else. Says "wrote N runs
// to OUT" on stderr, or the error, and returns false.
bool WriteDatasetDirectory(const Dataset& dataset, const std::string& out);

}  // namespace odocal::apps

#endif  // ODOCAL_APPS_OUTPUT_PATHS_H_
