#include "odocal/batch.h"

#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "fleet/simulated_dataset.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "odocal/calibration.h"
#include "odocal/dataset.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using testing::MakeTempDir;
using testing::SimulateSquare;

// The refinement recovers the truth of noise-free runs (refinement_test
// checks 1e-9); what the batch delivers must be that dataset's.
constexpr double kRefinedTolerance = 1e-9;

// Datasets whose true E_b differ, so that a result delivered for the wrong
// input is caught.
std::vector<double> TrueWheelbaseRatios() { return {0.99, 1.0, 1.01, 1.02}; }

std::vector<std::string> WriteDatasets(const std::string& tag) {
  const std::string root = MakeTempDir(tag);
  std::vector<std::string> paths;
  for (double e_b : TrueWheelbaseRatios()) {
    const std::string dir = root + "/e_b-" + std::to_string(e_b);
    std::string error;
    EXPECT_TRUE(WriteDataset(SimulateSquare(1.0, e_b, 1.005), dir, &error))
        << error;
    paths.push_back(dir);
  }
  return paths;
}

// What a single-dataset Calibrate gives for 'path' (one JSON line).
std::string CalibrateAlone(const std::string& path) {
  Dataset dataset;
  CalibrationResult result;
  std::string error;
  EXPECT_TRUE(LoadDataset(path, &dataset, &error)) << error;
  EXPECT_TRUE(Calibrate(dataset, CalibrationOptions(), &result, &error))
      << error;
  // The batch line has "input": the path as given, after "odocal_version"
  // (paths here need no JSON escaping).
  std::string line = ResultToJson(result, /*indent=*/-1);
  const std::string key = "\"odocal_version\":\"";
  const size_t end = line.find('"', line.find(key) + key.size()) + 1;
  return line.insert(end, ",\"input\":\"" + path + "\"");
}

// Every item CalibrateMany delivers, in delivery order.
std::vector<BatchItem> RunBatch(const std::vector<std::string>& paths,
                                const BatchOptions& options) {
  std::vector<BatchItem> items;
  std::string error;
  EXPECT_TRUE(CalibrateMany(
      paths,
      options,
      [&](const BatchItem& item) {
        items.push_back(item);
        return true;
      },
      &error))
      << error;
  return items;
}

std::vector<BatchItem> RunBatch(const std::vector<std::string>& paths,
                                int jobs,
                                size_t window = 0) {
  BatchOptions options;
  options.jobs = jobs;
  options.window = window;
  return RunBatch(paths, options);
}

TEST(CalibrateMany, DeliversEachDatasetsCalibrationInInputOrderForAnyJobs) {
  const std::vector<std::string> paths = WriteDatasets("fleet-batch-order");
  const std::vector<double> truths = TrueWheelbaseRatios();
  for (int jobs : {1, 2, 3, 8}) {
    for (size_t window : {size_t(0), size_t(1)}) {
      SCOPED_TRACE("jobs " + std::to_string(jobs) + ", window " +
                   std::to_string(window));
      const std::vector<BatchItem> items = RunBatch(paths, jobs, window);
      ASSERT_EQ(items.size(), paths.size());
      for (size_t i = 0; i < items.size(); ++i) {
        EXPECT_EQ(items[i].index, i);
        EXPECT_EQ(items[i].input, paths[i]);
        EXPECT_TRUE(items[i].ok) << items[i].error;
        EXPECT_EQ(items[i].json_line, CalibrateAlone(paths[i]));
        ASSERT_NE(items[i].result.Find("refined"), nullptr);
        EXPECT_NEAR(
            items[i].result.Find("refined")->e_b, truths[i], kRefinedTolerance);
      }
    }
  }
}

TEST(CalibrateMany, ABadDatasetInTheMiddleGivesAnErrorItemAndTheOthersGoOn) {
  std::vector<std::string> paths = WriteDatasets("fleet-batch-isolation");
  const std::string missing = paths[0] + "-does-not-exist";
  paths.insert(paths.begin() + 1, missing);
  Dataset cw_only = SimulateSquare(1.0, 1.0, 1.0);
  cw_only.runs.resize(2);  // No CCW run: no method can calibrate it.
  const std::string unusable = paths[0] + "-cw-only";
  std::string error;
  ASSERT_TRUE(WriteDataset(cw_only, unusable, &error)) << error;
  paths.insert(paths.begin() + 3, unusable);
  for (int jobs : {1, 2}) {
    SCOPED_TRACE("jobs " + std::to_string(jobs));
    const std::vector<BatchItem> items = RunBatch(paths, jobs);
    ASSERT_EQ(items.size(), paths.size());
    for (size_t i = 0; i < items.size(); ++i) {
      SCOPED_TRACE(paths[i]);
      EXPECT_EQ(items[i].input, paths[i]);
      const bool bad = i == 1 || i == 3;
      EXPECT_EQ(items[i].ok, !bad) << items[i].error;
      const nlohmann::json line = nlohmann::json::parse(items[i].json_line);
      if (bad) {
        EXPECT_EQ(line["input"], paths[i]);
        // The missing dataset is named by its path's last component; the
        // unusable one loaded, so by its own name.
        EXPECT_EQ(line["dataset"],
                  i == 1 ? std::filesystem::path(paths[i]).filename().string()
                         : cw_only.name);
        EXPECT_EQ(line["error"], items[i].error);
      } else {
        EXPECT_EQ(items[i].json_line, CalibrateAlone(paths[i]));
      }
    }
    EXPECT_NE(items[1].error.find(missing), std::string::npos)
        << items[1].error;
    EXPECT_EQ(items[3].error.rfind("estimation failed: ", 0), 0u)
        << items[3].error;
  }
}

TEST(CalibrateMany,
     BeforeLoadRunsOnTheLoadingThreadBeforeTheLoaderEvenOnFailure) {
  std::vector<std::string> paths = WriteDatasets("fleet-batch-before-load");
  paths.insert(paths.begin() + 2, paths[0] + "-does-not-exist");
  for (int jobs : {1, 2}) {
    SCOPED_TRACE("jobs " + std::to_string(jobs));
    std::mutex mutex;
    // Per path: the thread before_load ran on, and whether the loader then
    // ran on that thread after it.
    std::map<std::string, std::thread::id> hooked_on;
    std::map<std::string, bool> loaded_after;
    BatchOptions options;
    options.jobs = jobs;
    options.before_load = [&](const std::string& path) {
      std::lock_guard<std::mutex> lock(mutex);
      hooked_on[path] = std::this_thread::get_id();
      return "tag:" + path;
    };
    options.loader =
        [&](const std::string& path, Dataset* dataset, std::string* error) {
          {
            std::lock_guard<std::mutex> lock(mutex);
            const auto it = hooked_on.find(path);
            loaded_after[path] = it != hooked_on.end() &&
                                 it->second == std::this_thread::get_id();
          }
          return LoadDataset(path, dataset, error);
        };
    const std::vector<BatchItem> items = RunBatch(paths, options);
    ASSERT_EQ(items.size(), paths.size());
    for (size_t i = 0; i < items.size(); ++i) {
      EXPECT_EQ(items[i].ok, i != 2) << paths[i];
      EXPECT_EQ(items[i].before_load, "tag:" + paths[i]);
      EXPECT_TRUE(loaded_after[paths[i]]) << paths[i];
    }
  }
}

TEST(CalibrateMany, OnResultReturningFalseStopsTheBatch) {
  const std::vector<std::string> paths = WriteDatasets("fleet-batch-stop");
  BatchOptions options;
  options.jobs = 2;
  int delivered = 0;
  std::string error;
  EXPECT_FALSE(CalibrateMany(
      paths,
      options,
      [&](const BatchItem&) {
        ++delivered;
        return false;
      },
      &error));
  EXPECT_EQ(delivered, 1);
  EXPECT_NE(error.find("stopped"), std::string::npos) << error;
}

TEST(CalibrateMany, InvalidOptionsAreFalseWithAMessage) {
  BatchOptions options;
  options.jobs = -1;
  const auto accept = [](const BatchItem&) { return true; };
  std::string error;
  EXPECT_FALSE(CalibrateMany({"x"}, options, accept, &error));
  EXPECT_NE(error.find("jobs"), std::string::npos) << error;
  EXPECT_FALSE(CalibrateMany({"x"}, options, accept, nullptr));
  options.jobs = 1;
  options.calibration.methods = {"nonsense"};
  EXPECT_FALSE(CalibrateMany({"x"}, options, accept, &error));
  EXPECT_NE(error.find("nonsense"), std::string::npos) << error;
  options.calibration.methods.clear();
  EXPECT_FALSE(CalibrateMany({"x"}, options, nullptr, &error));
}

TEST(BatchOptions, ZeroJobsIsOneWorkerPerHardwareThreadAtMostOnePerDataset) {
  BatchOptions options;
  options.jobs = 0;
  EXPECT_GE(options.NumWorkers(1000), 1);
  EXPECT_EQ(options.NumWorkers(1), 1);
  options.jobs = 4;
  EXPECT_EQ(options.NumWorkers(1000), 4);
  EXPECT_EQ(options.NumWorkers(3), 3);
  EXPECT_EQ(options.NumWorkers(0), 0);
}

}  // namespace
}  // namespace odocal
