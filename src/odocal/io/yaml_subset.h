// A reader for the plain subset of YAML that odocal's own writers produce
// (dataset.yaml of `simulate` and `import`): block maps and block lists of
// maps indented by spaces, flow maps of plain scalars, plain and simple
// double-quoted scalars. yaml-cpp scans about 2 000 instructions per byte
// (docs/performance.md, issue 29); this reads such a file in a fraction of
// that and builds the same YAML::Node tree (types, scalars, key order).
//
// Anything outside the subset (comments, blank lines, tabs, CR, anchors,
// tags, block scalars, null values, escapes, duplicate keys, non-ASCII
// bytes, ...) is refused, and the caller parses the text with yaml-cpp.
// The tree carries no marks (line numbers): a caller whose reading of it
// fails reads the text again with yaml-cpp for its messages.
#ifndef ODOCAL_IO_YAML_SUBSET_H_
#define ODOCAL_IO_YAML_SUBSET_H_

#include <string_view>

#include "yaml-cpp/yaml.h"

namespace odocal::internal {

// True with '*root' (a map) when 'text' lies in the subset; false, '*root'
// untouched, otherwise.
bool ParseYamlSubset(std::string_view text, YAML::Node* root);

}  // namespace odocal::internal

#endif  // ODOCAL_IO_YAML_SUBSET_H_
