// The registry of live temporaries (files.h): what a stop signal removes.
#include <filesystem>
#include <mutex>
#include <set>
#include <string>
#include <system_error>

#include "odocal/files.h"

namespace odocal {
namespace {

struct Registry {
  std::mutex mutex;
  std::set<std::string> paths;
};

Registry& TheRegistry() {
  static Registry* registry = new Registry;  // Never destroyed: a signal
  return *registry;                          // may come during exit.
}

}  // namespace

bool CreateTemporary(const std::string& path,
                     const std::function<bool()>& create) {
  Registry& registry = TheRegistry();
  std::lock_guard<std::mutex> lock(registry.mutex);
  if (!create()) return false;
  registry.paths.insert(path);
  return true;
}

void ForgetTemporary(const std::string& path) {
  Registry& registry = TheRegistry();
  std::lock_guard<std::mutex> lock(registry.mutex);
  registry.paths.erase(path);
}

void RemoveTemporaries() {
  Registry& registry = TheRegistry();
  registry.mutex.lock();  // Held until the process exits.
  for (const std::string& path : registry.paths) {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  registry.paths.clear();
}

}  // namespace odocal
