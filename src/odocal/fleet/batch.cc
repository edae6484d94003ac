// CalibrateMany: the batch engine on the one worker pool (RunOrdered).
#include "odocal/batch.h"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <string>
#include <thread>
#include <utility>

#include "nlohmann/json.hpp"
#include "odocal/dataset.h"
#include "odocal/util/fail.h"
#include "odocal/util/ordered_parallel.h"

namespace odocal {
namespace {

using internal::Fail;

using Json = nlohmann::ordered_json;

// Thrown by the consumer to stop RunOrdered when on_result returns false.
struct StoppedByCaller {};

// The name a failure line gives its dataset: the loaded dataset's name, or,
// when it did not load, the last component of its path ("fleet/robot-7/" ->
// "robot-7"), so that success and failure lines both carry one.
std::string FailureName(const std::string& path, const Dataset* dataset) {
  if (dataset != nullptr && !dataset->name.empty()) return dataset->name;
  std::filesystem::path p = std::filesystem::path(path).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().string();
}

// {"input": PATH, "dataset": NAME, "error": MESSAGE}: joinable to its input
// like a result line.
BatchItem ErrorItem(BatchItem item,
                    const std::string& message,
                    const Dataset* dataset = nullptr) {
  item.ok = false;
  item.error = message;
  // Invalid UTF-8 (e.g. in a path) is replaced rather than thrown on.
  item.json_line = Json{
      {"input", item.input},
      {"dataset", FailureName(item.input, dataset)},
      {"error",
       message}}.dump(-1, ' ', false, Json::error_handler_t::replace);
  return item;
}

// The result JSON with "input": path after its "format" and
// "odocal_version" keys: --resume matches lines to inputs by it.
// ResultToJson writes those two first, as strings without escapes, so the
// path goes in after them as text; any other shape is parsed and written
// again (the same line, slower: a parse of the result per dataset).
std::string WithInput(std::string result_json, const std::string& path) {
  const std::string input =
      ",\"input\":" +
      Json(path).dump(-1, ' ', false, Json::error_handler_t::replace);
  const std::string head = "{\"format\":\"";
  const std::string version_key = "\",\"odocal_version\":\"";
  if (result_json.compare(0, head.size(), head) == 0) {
    const size_t format_end = result_json.find('"', head.size());
    const size_t version_end =
        format_end == std::string::npos ||
                result_json.compare(
                    format_end, version_key.size(), version_key) != 0
            ? std::string::npos
            : result_json.find('"', format_end + version_key.size());
    if (version_end != std::string::npos &&
        result_json.find('\\', head.size()) > version_end) {
      result_json.insert(version_end + 1, input);
      return result_json;
    }
  }
  const Json parsed = Json::parse(result_json);
  Json line = Json::object();
  for (const char* key : {"format", "odocal_version"}) {
    if (parsed.contains(key)) line[key] = parsed[key];
  }
  line["input"] = path;
  for (const auto& [key, value] : parsed.items()) {
    if (!line.contains(key)) line[key] = value;
  }
  return line.dump(-1, ' ', false, Json::error_handler_t::replace);
}

BatchItem LoadAndCalibrate(const std::string& path,
                           const CalibrationOptions& options,
                           const LoadOptions& load,
                           const decltype(BatchOptions::loader)& loader) {
  BatchItem item;
  item.input = path;
  Dataset dataset;
  std::string error;
  if (loader ? !loader(path, &dataset, &error)
             : !LoadDataset(path, load, &dataset, &error)) {
    return ErrorItem(std::move(item), error);
  }
  item.warnings = dataset.warnings;
  const bool calibrated = Calibrate(dataset, options, &item.result, &error);
  item.warnings.insert(item.warnings.end(),
                       item.result.warnings.begin(),
                       item.result.warnings.end());
  if (!calibrated || !item.result.IsUsable(&error)) {
    return ErrorItem(std::move(item), "estimation failed: " + error, &dataset);
  }
  item.ok = true;
  // What `odocal calibrate --json` writes, on one line: the same JSON value,
  // the same key order, the same numbers.
  item.json_line = WithInput(ResultToJson(item.result, /*indent=*/-1), path);
  return item;
}

// CalibrateOne with the batch's loader and before_load hook (whose value
// the item keeps whether the dataset loads or not).
BatchItem CalibrateGuarded(const std::string& path,
                           const CalibrationOptions& options,
                           const LoadOptions& load,
                           const decltype(BatchOptions::loader)& loader,
                           const decltype(BatchOptions::before_load)& hook) {
  BatchItem item;
  item.input = path;
  std::string before_load;
  try {
    if (hook) before_load = hook(path);
    item = LoadAndCalibrate(path, options, load, loader);
  } catch (const std::exception& e) {
    item =
        ErrorItem(std::move(item), std::string("internal error: ") + e.what());
  } catch (...) {
    item = ErrorItem(std::move(item), "internal error: unknown exception");
  }
  item.before_load = std::move(before_load);
  return item;
}

}  // namespace

bool BatchOptions::IsValid(std::string* error) const {
  if (jobs < 0 || jobs > 256) {
    return Fail(error, "jobs: expected 0..256, got " + std::to_string(jobs));
  }
  return calibration.IsValid(error);
}

int BatchOptions::NumWorkers(size_t num_datasets) const {
  const int threads =
      jobs > 0
          ? jobs
          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return static_cast<int>(
      std::min<size_t>(static_cast<size_t>(threads), num_datasets));
}

BatchItem CalibrateOne(const std::string& path,
                       const CalibrationOptions& options,
                       const LoadOptions& load) {
  return CalibrateGuarded(path, options, load, nullptr, nullptr);
}

bool CalibrateMany(const std::vector<std::string>& paths,
                   const BatchOptions& options,
                   const std::function<bool(const BatchItem&)>& on_result,
                   std::string* error) {
  if (!options.IsValid(error)) return false;
  if (!on_result) return Fail(error, "CalibrateMany: no on_result callback");
  const int workers = options.NumWorkers(paths.size());
  const size_t window = options.window > 0
                            ? options.window
                            : 2 * static_cast<size_t>(std::max(1, workers));
  try {
    internal::RunOrdered<BatchItem>(
        paths.size(),
        workers,
        window,
        [&](size_t i) {
          if (options.cancel != nullptr && options.cancel->load() != 0) {
            return BatchItem();  // Not delivered: the consumer stops.
          }
          BatchItem item = CalibrateGuarded(paths[i],
                                            options.calibration,
                                            options.load,
                                            options.loader,
                                            options.before_load);
          item.index = i;
          return item;
        },
        [&](size_t, const BatchItem& item) {  // Freed where computed.
          if (options.cancel != nullptr && options.cancel->load() != 0) {
            throw StoppedByCaller();
          }
          if (!on_result(item)) throw StoppedByCaller();
        });
  } catch (const StoppedByCaller&) {
    return Fail(error, "CalibrateMany: stopped by on_result");
  } catch (const std::exception& e) {
    return Fail(error,
                std::string("CalibrateMany: on_result threw: ") + e.what());
  } catch (...) {
    return Fail(error, "CalibrateMany: on_result threw");
  }
  return true;
}

}  // namespace odocal
