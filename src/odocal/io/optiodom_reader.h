// The OptiOdom recording reader (CONTRACT; datasets/optiodom/README.md).
//
// A recording directory holds <id>_metadata.csv and <id>_run-NN.csv, NN = 01
// .. N. Run files have no header; columns: t_s, x_gt_m, y_gt_m, yaw_gt_rad,
// right counts per cycle, left counts per cycle (right wheel first,
// increments per row). counts_per_rev = ngear * encRes.
#ifndef ODOCAL_IO_OPTIODOM_READER_H_
#define ODOCAL_IO_OPTIODOM_READER_H_

#include <string>

#include "odocal/dataset.h"

namespace odocal::internal {

// True when 'dir' holds a file named <id>_metadata.csv; sets 'metadata_path'
// to the first one found (in name order).
bool FindOptiOdomMetadata(const std::string& dir, std::string* metadata_path);

// Loads the recording in 'dir'. Square recordings become UMBmark datasets
// (first N/2 runs CW, end = last ground-truth pose), others trajectories
// with ground truth; see docs/datasets.md for the rule.
bool LoadOptiOdom(const std::string& dir, Dataset* dataset, std::string* error);

}  // namespace odocal::internal

#endif  // ODOCAL_IO_OPTIODOM_READER_H_
