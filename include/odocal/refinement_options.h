// The refinement options as the front ends set them (docs/refinement.md,
// "Options"): one table of names, kinds and help texts, and one setter
// that parses a value given as text, validates it and owns the front ends'
// rules (0 means unlimited for segment_distance_m and segment_turn_rad;
// NaN and infinities are refused). `odocal calibrate` / `batch` flags
// (apps/common_flags.cc) and the Python keywords of calibrate()
// (python/src/module.cc) both go through SetRefinementOption, so a
// (name, value) pair means the same in each.
//
// Units: as in RefinementOptions (metres, radians).
#ifndef ODOCAL_REFINEMENT_OPTIONS_H_
#define ODOCAL_REFINEMENT_OPTIONS_H_

#include <string>
#include <vector>

#include "odocal/refinement.h"

namespace odocal {

// The most Ceres iterations per solve a front end may ask for.
constexpr int kMaxRefinementIterations = 100000;

enum class RefinementOptionKind {
  kText,     // One of a few names ("huber").
  kNumber,   // A finite double.
  kInteger,  // A whole number.
  kBool,     // "true" or "false".
};

struct RefinementOptionInfo {
  const char* name;  // The flag and the keyword: "segment_distance_m".
  RefinementOptionKind kind;
  const char* help;
};

// Every option, in RefinementOptionNames() order.
const std::vector<RefinementOptionInfo>& RefinementOptionTable();

// Sets option 'name' of 'options' from 'text' ("huber", "0.5", "100",
// "true"). Returns false with 'error' ("<name>: <what is wrong>") for an
// unknown name, a value of the wrong kind, NaN or an infinity, or a value
// out of its range. The box's min < max is checked by IsValid, once all
// options are set.
bool SetRefinementOption(const std::string& name,
                         const std::string& text,
                         RefinementOptions* options,
                         std::string* error);

// The value of option 'name' in 'options' as SetRefinementOption reads it
// (an unlimited segment is "0"); "" for an unknown name.
std::string RefinementOptionValue(const RefinementOptions& options,
                                  const std::string& name);

}  // namespace odocal

#endif  // ODOCAL_REFINEMENT_OPTIONS_H_
