// ImportBag and DescribeBag in a build without the bag part's readers
// (src/odocal/bag/*.cc absent: the ros branch before the bag branch is
// merged). src/odocal/ros/CMakeLists.txt compiles this file instead of
// bag_import.cc only then; every call says so instead of reading anything.
#include <string>

#include "odocal/ros_import.h"

namespace odocal {
namespace {

bool NoReaders(const std::string& path, std::string* error) {
  if (error != nullptr) {
    *error = path +
             ": this odocal was built without the bag readers "
             "(src/odocal/bag); rebuild with them to read ROS bags";
  }
  return false;
}

}  // namespace

bool ImportBag(const std::string& path,
               const ImportConfig& config,
               Dataset* dataset,
               ImportReport* report,
               std::string* error) {
  (void)config, (void)dataset, (void)report;
  return NoReaders(path, error);
}

bool DescribeBag(const std::string& path, BagInfo* info, std::string* error) {
  (void)info;
  return NoReaders(path, error);
}

}  // namespace odocal
