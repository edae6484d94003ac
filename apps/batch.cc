// odocal batch: calibrates many datasets, one result object per line (JSONL).
//
// Workers (std::thread) take dataset indices from one atomic counter; the
// main thread writes the results in input order. A worker may start index i
// only when i < next_to_write + window (window = 2 x jobs), so at most
// 'window' finished results wait for an earlier, slower one: memory does
// not grow with the number of datasets.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "apps/calibration_flags.h"
#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "apps/flags.h"
#include "nlohmann/json.hpp"
#include "odocal/calibration.h"
#include "odocal/dataset.h"

namespace odocal::apps {
namespace {

using Json = nlohmann::ordered_json;

// The outcome of one dataset.
struct Item {
  bool ok = false;
  std::string line;                   // The JSONL line, without newline.
  std::string message;                // For the progress line.
  std::vector<std::string> warnings;  // The loader's warnings.
};

std::string Dump(const Json& json) {
  // Invalid UTF-8 (e.g. in a path) is replaced rather than thrown on.
  return json.dump(-1, ' ', false, Json::error_handler_t::replace);
}

Item ErrorItem(const std::string& path, const std::string& message) {
  Item item;
  Json json = Json::object();
  json["dataset"] = path;
  json["error"] = message;
  item.line = Dump(json);
  item.message = "error: " + message;
  return item;
}

// Loads and calibrates one dataset. The result line is ResultToJson (what
// `odocal calibrate --json` writes) in compact form, so that it fits on one
// line: the same JSON value, the same key order, the same numbers.
Item Process(const std::string& path, const CalibrationOptions& options) {
  try {
    Dataset dataset;
    std::string error;
    if (!LoadDataset(path, &dataset, &error)) return ErrorItem(path, error);
    CalibrationResult result;
    if (!Calibrate(dataset, options, &result, &error)) {
      Item item = ErrorItem(path, "estimation failed: " + error);
      item.warnings = dataset.warnings;
      return item;
    }
    Item item;
    item.ok = true;
    item.line = ResultToJson(result, /*indent=*/-1);
    item.warnings = dataset.warnings;
    item.message = "ok";
    if (const MethodEstimate* estimate = result.Find(result.ros_method)) {
      char buffer[96];
      std::snprintf(buffer,
                    sizeof(buffer),
                    "ok (%s: E_b = %.6f, E_d = %.6f)",
                    estimate->method.c_str(),
                    estimate->e_b,
                    estimate->e_d);
      item.message = buffer;
    }
    return item;
  } catch (const std::exception& e) {
    return ErrorItem(path, std::string("internal error: ") + e.what());
  }
}

// Reads a manifest: one dataset path per line; blank lines and lines that
// start with '#' are skipped, surrounding white space is trimmed.
bool ReadManifest(const std::string& path,
                  std::vector<std::string>* datasets,
                  std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot read: " + std::strerror(errno);
    return false;
  }
  std::string line;
  while (std::getline(in, line)) {
    const size_t begin = line.find_first_not_of(" \t\r");
    if (begin == std::string::npos || line[begin] == '#') continue;
    const size_t end = line.find_last_not_of(" \t\r");
    datasets->push_back(line.substr(begin, end - begin + 1));
  }
  if (in.bad()) {
    *error = path + ": read error: " + std::strerror(errno);
    return false;
  }
  if (datasets->empty()) {
    *error = path + ": no dataset paths (one per line expected)";
    return false;
  }
  return true;
}

// Parses "i/n" with 0 <= i < n.
bool ParseShard(const std::string& text, size_t* index, size_t* count) {
  const size_t slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) {
    return false;
  }
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  if (a.find_first_not_of("0123456789") != std::string::npos ||
      b.find_first_not_of("0123456789") != std::string::npos || a.size() > 9 ||
      b.size() > 9) {
    return false;
  }
  *index = std::stoul(a);
  *count = std::stoul(b);
  return *count >= 1 && *index < *count;
}

// The JSONL output: streamed to a temporary file beside the target and
// renamed over it at the end ("-": streamed to stdout).
class JsonlWriter {
 public:
  bool Open(const std::string& path, std::string* error) {
    path_ = path;
    if (path == "-") {
      file_ = stdout;
      return true;
    }
    std::string pattern = path + ".tmp.XXXXXX";
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    const int fd = ::mkstemp(buffer.data());
    if (fd < 0) {
      *error = path + ": cannot write: " + std::strerror(errno);
      return false;
    }
    tmp_path_ = buffer.data();
    file_ = ::fdopen(fd, "wb");
    if (file_ == nullptr) {
      *error = path + ": cannot write: " + std::strerror(errno);
      ::close(fd);
      std::remove(tmp_path_.c_str());
      return false;
    }
    return true;
  }

  bool WriteLine(const std::string& line, std::string* error) {
    if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() ||
        std::fputc('\n', file_) == EOF) {
      *error = path_ + ": cannot write: " + std::strerror(errno);
      return false;
    }
    if (file_ == stdout) std::fflush(stdout);
    return true;
  }

  // Flushes, syncs and renames the temporary file over the target.
  bool Commit(std::string* error) {
    if (file_ == stdout) return std::fflush(stdout) == 0;
    const bool flushed =
        std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!flushed || !closed ||
        std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
      *error = path_ + ": cannot write: " + std::strerror(errno);
      std::remove(tmp_path_.c_str());
      return false;
    }
    return true;
  }

  // Drops the temporary file (the target is left as it was).
  void Abandon() {
    if (file_ == nullptr || file_ == stdout) return;
    std::fclose(file_);
    file_ = nullptr;
    std::remove(tmp_path_.c_str());
  }

 private:
  std::string path_;
  std::string tmp_path_;
  std::FILE* file_ = nullptr;
};

}  // namespace

int RunBatch(int argc, char** argv) {
  int jobs = 1;
  std::string shard_flag = "0/1";
  std::string jsonl_path;
  std::string manifest_path;
  MethodFlags method_flags;
  FlagSet flags(
      "batch --jsonl=FILE [--jobs=N] [--shard=i/n] [--methods=LIST] "
      "(DATASET... | --manifest=FILE)",
      "Calibrates many datasets like 'odocal calibrate' and writes one result "
      "object\n(odocal-result/1, the --json of calibrate in compact form) per "
      "line, in input order.\nA dataset that fails gives {\"dataset\": PATH, "
      "\"error\": MESSAGE} and the others go on.\nExit status: 0 all "
      "succeeded, 4 some failed, 3 unusable manifest or output, 2 usage.\n"
      "Progress goes to stderr. See docs/fleet.md.");
  flags.AddString("jsonl",
                  &jsonl_path,
                  "output file, one JSON object per line (required; written "
                  "to a temporary file and renamed at the end; - = stdout)");
  flags.AddString("manifest",
                  &manifest_path,
                  "file with one dataset path per line (# comments and blank "
                  "lines skipped), instead of DATASET arguments");
  flags.AddInt("jobs", &jobs, "worker threads (0 = one per hardware thread)");
  flags.AddString("shard",
                  &shard_flag,
                  "process only the datasets k (0-based input position) with "
                  "k mod n = i, for i in [0, n)");
  AddMethodFlags(&flags, &method_flags);
  std::vector<std::string> datasets;
  int exit_code = kExitOk;
  if (!flags.ParseOrExit(argc, argv, &datasets, &exit_code)) {
    return exit_code;
  }
  if (jsonl_path.empty()) {
    flags.PrintUsageError("--jsonl=FILE is required");
    return kExitUsage;
  }
  if (flags.WasSet("manifest") && manifest_path.empty()) {
    flags.PrintUsageError("--manifest: empty file name");
    return kExitUsage;
  }
  if (!manifest_path.empty() && !datasets.empty()) {
    flags.PrintUsageError(
        "give DATASET arguments or --manifest, not both (unexpected '" +
        datasets[0] + "')");
    return kExitUsage;
  }
  if (manifest_path.empty() && datasets.empty()) {
    flags.PrintUsageError("no datasets: give DATASET... or --manifest=FILE");
    return kExitUsage;
  }
  if (jobs < 0) {
    flags.PrintUsageError("--jobs: expected a count >= 0, got " +
                          std::to_string(jobs));
    return kExitUsage;
  }
  if (jobs == 0) jobs = std::max(1u, std::thread::hardware_concurrency());
  size_t shard_index = 0, shard_count = 1;
  if (!ParseShard(shard_flag, &shard_index, &shard_count)) {
    flags.PrintUsageError("--shard: expected i/n with 0 <= i < n, got \"" +
                          shard_flag + "\"");
    return kExitUsage;
  }
  CalibrationOptions options;
  std::string error;
  if (!ApplyMethodFlags(flags, method_flags, &options, &error) ||
      !options.IsValid(&error)) {
    flags.PrintUsageError(error);
    return kExitUsage;
  }
  if (!manifest_path.empty() &&
      !ReadManifest(manifest_path, &datasets, &error)) {
    std::cerr << "odocal: " << error << "\n";
    return kExitInput;
  }
  const size_t total = datasets.size();
  if (shard_count > 1) {
    std::vector<std::string> mine;
    for (size_t k = shard_index; k < datasets.size(); k += shard_count) {
      mine.push_back(std::move(datasets[k]));
    }
    datasets.swap(mine);
    std::cerr << "odocal batch: shard " << shard_index << "/" << shard_count
              << ": " << datasets.size() << " of " << total << " datasets\n";
  }

  JsonlWriter writer;
  if (!writer.Open(jsonl_path, &error)) {
    std::cerr << "odocal: " << error << "\n";
    return kExitInput;
  }

  const size_t n = datasets.size();
  const size_t num_workers = std::min<size_t>(static_cast<size_t>(jobs), n);
  const size_t window = 2 * std::max<size_t>(1, num_workers);
  std::atomic<size_t> next_index{0};
  std::mutex mutex;
  std::condition_variable changed;
  size_t next_to_write = 0;     // Guarded by 'mutex'.
  bool stop = false;            // Guarded by 'mutex'.
  std::map<size_t, Item> done;  // Guarded by 'mutex'; at most 'window'.

  auto work = [&]() {
    while (true) {
      const size_t i = next_index.fetch_add(1);
      if (i >= n) return;
      {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait(lock, [&] { return stop || i < next_to_write + window; });
        if (stop) return;
      }
      Item item = Process(datasets[i], options);
      {
        std::lock_guard<std::mutex> lock(mutex);
        done.emplace(i, std::move(item));
      }
      changed.notify_all();
    }
  };
  std::vector<std::thread> workers;
  for (size_t w = 0; w < num_workers; ++w) workers.emplace_back(work);

  const auto start = std::chrono::steady_clock::now();
  size_t failed = 0;
  bool write_ok = true;
  for (size_t k = 0; k < n; ++k) {
    Item item;
    {
      std::unique_lock<std::mutex> lock(mutex);
      changed.wait(lock, [&] { return done.count(k) > 0; });
      auto it = done.find(k);
      item = std::move(it->second);
      done.erase(it);
      next_to_write = k + 1;
    }
    changed.notify_all();
    for (const std::string& warning : item.warnings) {
      std::cerr << "odocal: " << datasets[k] << ": warning: " << warning
                << "\n";
    }
    if (!item.ok) ++failed;
    std::cerr << "odocal batch: [" << k + 1 << "/" << n << "] " << datasets[k]
              << ": " << item.message << "\n";
    if (!writer.WriteLine(item.line, &error)) {
      write_ok = false;
      std::lock_guard<std::mutex> lock(mutex);
      stop = true;
      break;
    }
  }
  changed.notify_all();
  for (std::thread& worker : workers) worker.join();
  if (!write_ok || !writer.Commit(&error)) {
    writer.Abandon();
    std::cerr << "odocal: " << error << "\n";
    return kExitInput;
  }
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  struct rusage usage;
  const double peak_rss_mb =
      ::getrusage(RUSAGE_SELF, &usage) == 0 ? usage.ru_maxrss / 1024.0 : 0.0;
  char summary[200];
  std::snprintf(summary,
                sizeof(summary),
                "%zu datasets, %zu ok, %zu failed, %.2f s (%.1f datasets/s, "
                "%zu jobs, peak RSS %.1f MB)",
                n,
                n - failed,
                failed,
                elapsed_s,
                elapsed_s > 0.0 ? static_cast<double>(n) / elapsed_s : 0.0,
                num_workers,
                peak_rss_mb);
  std::cerr << "odocal batch: " << summary << "; wrote " << jsonl_path << "\n";
  return failed == 0 ? kExitOk : kExitEstimation;
}

}  // namespace odocal::apps
