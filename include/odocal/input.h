// One input of calibrate, batch, validate and the Python package, whatever
// it holds: an odocal dataset (dataset.yaml), an OptiOdom recording
// directory, or a ROS recording read with an import config (ros_import.h).
// One detector says what a path holds from its contents (the files of a
// directory, a file's magic bytes), never from its name, and one loader
// hands each format to its reader: LoadDataset for the dataset formats
// (a new dataset.yaml experiment type plugs in there), ImportBag for the
// bag formats (docs/ros.md).
//
// Units & frames: as the Dataset the readers fill (dataset.h).
#ifndef ODOCAL_INPUT_H_
#define ODOCAL_INPUT_H_

#include <string>

#include "odocal/dataset.h"
#include "odocal/ros_import.h"

namespace odocal {

enum class InputFormat {
  kNone,      // Nothing odocal reads (or nothing there).
  kDataset,   // A directory with dataset.yaml, or that file.
  kOptiOdom,  // A directory with an <id>_metadata.csv, or that file.
  kMcap,      // An MCAP file.
  kRosbag2,   // A rosbag2 directory (metadata.yaml, no dataset.yaml).
  kSqlite3,   // A rosbag2 .db3 file on its own.
  kRos1Bag,   // A ROS 1 bag ("#ROSBAG V"; only version 2.0 is read).
};
// "none", "dataset", "optiodom", "mcap", "rosbag2", "sqlite3", "ros1".
const char* InputFormatName(InputFormat format);
// kMcap, kRosbag2, kSqlite3, kRos1Bag: read with an import config.
bool IsBagFormat(InputFormat format);

// What 'path' holds. Sets 'problem' (may be null; cleared otherwise) to one
// line "<path>: <what>" when the contents say what the file is but odocal
// does not read it: a ROS 1 bag of a version other than 2.0 (returned as
// kRos1Bag), a zstd-compressed file of a rosbag2 directory (kNone).
InputFormat DetectInputFormat(const std::string& path, std::string* problem);

struct InputOptions {
  LoadOptions load;  // For the dataset formats.
  // The import config for the bag formats; null when none was given. When
  // the path is the config's own file, its bags (bags: [...]) are read.
  const ImportConfig* config = nullptr;
  // How the front end asks for a config, in the message for a bag without
  // one: "give --config=FILE" (the CLI), "pass config=FILE" (Python).
  std::string config_hint = "give --config=FILE";
  // How the front end names bags, in the message for the config's own file
  // when the config lists none: "give a BAG argument" (the CLI), "give
  // paths" (Python).
  std::string bags_hint = "give a BAG argument";
};

// Loads the input 'path' into 'dataset' (must not be null) and, for a bag,
// its segmentation into 'report' (may be null). False with 'error' (may be
// null; one line naming the path and what is wrong) for a path that does
// not load: a reader's error, a bag without a config, a config given for a
// dataset, the problem DetectInputFormat found. Thread-safe.
bool LoadInput(const std::string& path,
               const InputOptions& options,
               Dataset* dataset,
               ImportReport* report,
               std::string* error);

}  // namespace odocal

#endif  // ODOCAL_INPUT_H_
