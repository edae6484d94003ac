// odocal batch: calibrates many datasets, one result object per line (JSONL):
// flag handling, odocal::CalibrateMany (input order, bounded window, one
// failing dataset does not stop the others) and the output file.
#include "odocal/batch.h"

#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "apps/calibration_flags.h"
#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "apps/flags.h"
#include "odocal/calibration.h"

namespace odocal::apps {
namespace {

// The progress line of one dataset.
std::string ProgressMessage(const BatchItem& item) {
  if (!item.ok) return "error: " + item.error;
  const MethodEstimate* estimate = item.result.Find(item.result.ros_method);
  if (estimate == nullptr) return "ok";
  char buffer[96];
  std::snprintf(buffer,
                sizeof(buffer),
                "ok (%s: E_b = %.6f, E_d = %.6f)",
                estimate->method.c_str(),
                estimate->e_b,
                estimate->e_d);
  return buffer;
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

// Keeps the datasets k (input position) with k mod count = index.
void SelectShard(size_t index,
                 size_t count,
                 std::vector<std::string>* datasets) {
  const size_t total = datasets->size();
  std::vector<std::string> mine;
  for (size_t k = index; k < total; k += count) {
    mine.push_back(std::move((*datasets)[k]));
  }
  datasets->swap(mine);
  std::cerr << "odocal batch: shard " << index << "/" << count << ": "
            << datasets->size() << " of " << total << " datasets\n";
}

// The parsed command line.
struct BatchCommand {
  std::vector<std::string> datasets;  // After --manifest and --shard.
  std::string jsonl_path;
  BatchOptions options;
};

// Parses and validates the flags; returns false with 'exit_code' set when
// the command must stop (--help, a usage error, an unreadable manifest).
bool ParseBatchCommand(int argc,
                       char** argv,
                       BatchCommand* command,
                       int* exit_code) {
  std::string shard_flag = "0/1";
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
                  &command->jsonl_path,
                  "output file, one JSON object per line (required; written "
                  "to a temporary file and renamed at the end; - = stdout)");
  flags.AddString("manifest",
                  &manifest_path,
                  "file with one dataset path per line (# comments and blank "
                  "lines skipped), instead of DATASET arguments");
  flags.AddInt("jobs",
               &command->options.jobs,
               "worker threads (0 = one per hardware thread)");
  flags.AddString("shard",
                  &shard_flag,
                  "process only the datasets k (0-based input position) with "
                  "k mod n = i, for i in [0, n)");
  AddMethodFlags(&flags, &method_flags);
  std::vector<std::string>& datasets = command->datasets;
  *exit_code = kExitOk;
  if (!flags.ParseOrExit(argc, argv, &datasets, exit_code)) return false;
  const auto usage_error = [&](const std::string& message) {
    flags.PrintUsageError(message);
    *exit_code = kExitUsage;
    return false;
  };
  if (command->jsonl_path.empty()) {
    return usage_error("--jsonl=FILE is required");
  }
  if (flags.WasSet("manifest") && manifest_path.empty()) {
    return usage_error("--manifest: empty file name");
  }
  if (!manifest_path.empty() && !datasets.empty()) {
    return usage_error(
        "give DATASET arguments or --manifest, not both (unexpected '" +
        datasets[0] + "')");
  }
  if (manifest_path.empty() && datasets.empty()) {
    return usage_error("no datasets: give DATASET... or --manifest=FILE");
  }
  if (command->options.jobs < 0) {
    return usage_error("--jobs: expected a count >= 0, got " +
                       std::to_string(command->options.jobs));
  }
  size_t shard_index = 0, shard_count = 1;
  if (!ParseShard(shard_flag, &shard_index, &shard_count)) {
    return usage_error("--shard: expected i/n with 0 <= i < n, got \"" +
                       shard_flag + "\"");
  }
  std::string error;
  if (!ApplyMethodFlags(
          flags, method_flags, &command->options.calibration, &error) ||
      !command->options.IsValid(&error)) {
    return usage_error(error);
  }
  if (!manifest_path.empty() &&
      !ReadManifest(manifest_path, &datasets, &error)) {
    std::cerr << "odocal: " << error << "\n";
    *exit_code = kExitInput;
    return false;
  }
  if (shard_count > 1) SelectShard(shard_index, shard_count, &datasets);
  return true;
}

// The last progress line: counts, time, throughput and peak memory.
void PrintSummary(size_t num_datasets,
                  size_t num_failed,
                  int num_workers,
                  double elapsed_s,
                  const std::string& jsonl_path) {
  struct rusage usage;
  const double peak_rss_mb =
      ::getrusage(RUSAGE_SELF, &usage) == 0 ? usage.ru_maxrss / 1024.0 : 0.0;
  char summary[200];
  std::snprintf(
      summary,
      sizeof(summary),
      "%zu datasets, %zu ok, %zu failed, %.2f s (%.1f datasets/s, "
      "%d jobs, peak RSS %.1f MB)",
      num_datasets,
      num_datasets - num_failed,
      num_failed,
      elapsed_s,
      elapsed_s > 0.0 ? static_cast<double>(num_datasets) / elapsed_s : 0.0,
      num_workers,
      peak_rss_mb);
  std::cerr << "odocal batch: " << summary << "; wrote " << jsonl_path << "\n";
}

}  // namespace

int RunBatch(int argc, char** argv) {
  BatchCommand command;
  int exit_code = kExitOk;
  if (!ParseBatchCommand(argc, argv, &command, &exit_code)) return exit_code;
  const std::vector<std::string>& datasets = command.datasets;

  JsonlWriter writer;
  std::string error;
  if (!writer.Open(command.jsonl_path, &error)) {
    std::cerr << "odocal: " << error << "\n";
    return kExitInput;
  }
  const auto start = std::chrono::steady_clock::now();
  const size_t n = datasets.size();
  size_t failed = 0;
  std::string write_error;
  const bool all_written = CalibrateMany(
      datasets,
      command.options,
      [&](const BatchItem& item) {
        for (const std::string& warning : item.warnings) {
          std::cerr << "odocal: " << item.input << ": warning: " << warning
                    << "\n";
        }
        if (!item.ok) ++failed;
        std::cerr << "odocal batch: [" << item.index + 1 << "/" << n << "] "
                  << item.input << ": " << ProgressMessage(item) << "\n";
        return writer.WriteLine(item.json_line, &write_error);
      },
      &error);
  if (!all_written || !writer.Commit(&error)) {
    writer.Abandon();
    std::cerr << "odocal: " << (write_error.empty() ? error : write_error)
              << "\n";
    return kExitInput;
  }
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  PrintSummary(
      n, failed, command.options.NumWorkers(n), elapsed_s, command.jsonl_path);
  return failed == 0 ? kExitOk : kExitEstimation;
}

}  // namespace odocal::apps
