// odocal batch: calibrates many datasets, one result object per line (JSONL):
// flag handling, odocal::CalibrateMany (input order, bounded window, one
// failing dataset does not stop the others) and the output file.
#include "odocal/batch.h"

#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "apps/bag_input.h"
#include "apps/batch_resume.h"
#include "apps/command_flags.h"
#include "apps/commands.h"
#include "apps/common_flags.h"
#include "apps/exit_codes.h"
#include "apps/output_paths.h"
#include "gflags/gflags.h"
#include "odocal/calibration.h"
#include "odocal/files.h"

DEFINE_string(jsonl,
              "",
              "output file, one JSON object per line (required; written to a "
              "temporary file and renamed at the end; - = stdout)");
DEFINE_string(manifest,
              "",
              "file with one dataset path per line (# comments and blank "
              "lines skipped), instead of DATASET arguments");
DEFINE_string(shard,
              "0/1",
              "process only the datasets k (0-based input position) with k "
              "mod n = i, for i in [0, n)");
DEFINE_bool(resume,
            false,
            "keep the lines of an existing --jsonl file (complete or cut "
            "short) that match the input at their position; compute the "
            "rest");

namespace odocal::apps {
namespace {

// Set by SIGINT/SIGTERM: no further dataset is started, the temporary
// output is removed and the command exits 128 + signal.
std::atomic<int> g_stop_signal{0};

extern "C" void OnStopSignal(int signal_number) {
  g_stop_signal.store(signal_number);
}

void InstallStopHandlers() {
  struct sigaction action = {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // A second signal ends the process.
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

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

// A manifest of a million dataset paths is a few tens of MiB.
constexpr uint64_t kMaxManifestBytes = uint64_t{256} << 20;

// Reads a manifest: one dataset path per line; blank lines and lines that
// start with '#' are skipped, surrounding white space is trimmed.
bool ReadManifest(const std::string& path,
                  std::vector<std::string>* datasets,
                  std::string* error) {
  // The one open of user files (odocal/files.h): a FIFO or a device is
  // refused, not read forever.
  std::string text;
  if (!ReadInputFile(path, kMaxManifestBytes, &text, error)) return false;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const size_t begin = line.find_first_not_of(" \t\r");
    if (begin == std::string::npos || line[begin] == '#') continue;
    const size_t end = line.find_last_not_of(" \t\r");
    datasets->push_back(line.substr(begin, end - begin + 1));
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
  InputLoader inputs;  // options.loader reads through it.
};

const CommandSpec& BatchSpec() {
  static const CommandSpec spec{
      "batch --jsonl=FILE [--jobs=N] [--shard=i/n] [--methods=LIST] "
      "(DATASET... | --manifest=FILE)",
      "Calibrates many datasets like 'odocal calibrate' and writes one result "
      "object\n(odocal-result/1, the --json of calibrate in compact form, "
      "with the input path as\n\"input\") per line, in input order. A "
      "dataset that fails gives {\"dataset\": PATH,\n\"error\": MESSAGE} "
      "and the others go on. SIGINT/SIGTERM remove the temporary\nfile (exit "
      "130/143). Exit status: 0 all succeeded, 4 some failed, 3 unusable\n"
      "manifest or output, 2 usage. See docs/fleet.md. ROS bags are read\n"
      "with --config (docs/ros.md); without DATASET or --manifest, the bags "
      "the\n--config lists (bags: [...]) are one input.",
      Concat({"jsonl",
              "manifest",
              "jobs",
              "shard",
              "resume",
              "progress",
              "allow_outside",
              "config"},
             MethodFlagNames()),
      {}};
  return spec;
}

// Parses and validates the flags; returns false with 'exit_code' set when
// the command must stop (--help, a usage error, an unreadable manifest).
bool ParseBatchCommand(int argc,
                       char** argv,
                       BatchCommand* command,
                       int* exit_code) {
  const CommandSpec& spec = BatchSpec();
  std::vector<std::string>& datasets = command->datasets;
  *exit_code = kExitOk;
  if (!ParseCommandLine(spec, argc, argv, &datasets, exit_code)) return false;
  const auto usage_error = [&](const std::string& message) {
    PrintUsageError(spec, message);
    *exit_code = kExitUsage;
    return false;
  };
  command->jsonl_path = FLAGS_jsonl;
  const std::string& manifest_path = FLAGS_manifest;
  if (command->jsonl_path.empty()) {
    return usage_error("--jsonl=FILE is required");
  }
  if (FlagWasSet("manifest") && manifest_path.empty()) {
    return usage_error("--manifest: empty file name");
  }
  if (!manifest_path.empty() && !datasets.empty()) {
    return usage_error(
        "give DATASET arguments or --manifest, not both (unexpected '" +
        datasets[0] + "')");
  }
  if (manifest_path.empty() && datasets.empty() && !FLAGS_config.empty()) {
    datasets.push_back(FLAGS_config);  // The config's bags (bag_input.h).
  }
  if (manifest_path.empty() && datasets.empty()) {
    return usage_error("no datasets: give DATASET... or --manifest=FILE");
  }
  if (FLAGS_resume && IsStreamPath(command->jsonl_path)) {
    return usage_error("--resume needs --jsonl to be a regular file");
  }
  std::string error;
  command->options.jobs = FLAGS_jobs;
  command->options.load = LoadOptionsFromFlags();
  if (!ResolveJobs(&command->options.jobs, &error)) return usage_error(error);
  size_t shard_index = 0, shard_count = 1;
  if (!ParseShard(FLAGS_shard, &shard_index, &shard_count)) {
    return usage_error("--shard: expected i/n with 0 <= i < n, got \"" +
                       FLAGS_shard + "\"");
  }
  if (!ApplyMethodFlags(&command->options.calibration, &error) ||
      !command->options.IsValid(&error)) {
    return usage_error(error);
  }
  std::vector<std::string> inputs = datasets;
  if (!manifest_path.empty()) inputs.push_back(manifest_path);
  if (!FLAGS_config.empty()) inputs.push_back(FLAGS_config);
  if (!CheckOutputPaths({{"jsonl", command->jsonl_path}}, inputs, &error)) {
    return usage_error(error);
  }
  if (!command->inputs.Init(command->options.load)) {
    *exit_code = kExitInput;
    return false;
  }
  command->inputs.ApplySkidSteer(&command->options.calibration);
  command->options.loader =
      [inputs = &command->inputs](
          const std::string& path, Dataset* dataset, std::string* load_error) {
        return inputs->Load(path, dataset, nullptr, load_error);
      };
  if (!manifest_path.empty() &&
      !ReadManifest(manifest_path, &datasets, &error)) {
    std::cerr << "odocal: " << PrintableText(error) << "\n";
    *exit_code = kExitInput;
    return false;
  }
  if (!manifest_path.empty() &&
      !CheckOutputPaths({{"jsonl", command->jsonl_path}},
                        datasets,
                        &error,
                        command->options.NumWorkers(datasets.size()))) {
    return usage_error(error);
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

// Delivers the lines kept by --resume; counts the failed ones.
bool WriteKeptLines(const std::vector<std::string>& kept,
                    AtomicFileWriter* writer,
                    size_t* failed,
                    std::string* error) {
  for (const std::string& line : kept) {
    if (IsBatchErrorLine(line)) ++*failed;
    if (!writer->Append(line + "\n", error)) return false;
  }
  return true;
}

}  // namespace

int RunBatch(int argc, char** argv) {
  BatchCommand command;
  int exit_code = kExitOk;
  if (!ParseBatchCommand(argc, argv, &command, &exit_code)) return exit_code;
  std::vector<std::string> kept;
  std::string error;
  const std::string options_fingerprint = OptionsFingerprint();
  if (FLAGS_resume && !ReadResumableLines(command.jsonl_path,
                                          command.datasets,
                                          options_fingerprint,
                                          &kept,
                                          &error)) {
    std::cerr << "odocal: " << PrintableText(error) << "\n";
    return kExitInput;
  }
  const size_t n = command.datasets.size();
  const std::vector<std::string> todo(command.datasets.begin() + kept.size(),
                                      command.datasets.end());
  // Each input's identity as it is before it is read (--resume, later),
  // taken by the worker that reads it.
  command.options.before_load = ResumeInputFingerprint;
  const bool progress = ShowProgress();
  if (FLAGS_resume) {
    std::cerr << "odocal batch: resume: kept " << kept.size() << " of " << n
              << " lines\n";
  }
  AtomicFileWriter writer;
  size_t failed = 0;
  if (!writer.Open(command.jsonl_path, &error) ||
      !WriteKeptLines(kept, &writer, &failed, &error)) {
    std::cerr << "odocal: " << PrintableText(error) << "\n";
    return kExitInput;
  }
  InstallStopHandlers();
  command.options.cancel = &g_stop_signal;
  const auto start = std::chrono::steady_clock::now();
  std::string write_error;
  const bool all_written = CalibrateMany(
      todo,
      command.options,
      [&](const BatchItem& item) {
        for (const std::string& warning : item.warnings) {
          std::cerr << "odocal: " << PrintableText(item.input)
                    << ": warning: " << PrintableText(warning) << "\n";
        }
        if (!item.ok) ++failed;
        if (progress) {
          std::cerr << "odocal batch: [" << kept.size() + item.index + 1 << "/"
                    << n << "] " << PrintableText(item.input) << ": "
                    << ProgressMessage(item) << "\n";
        }
        const std::string line = WithResumeKey(
            item.json_line, options_fingerprint, item.before_load);
        return writer.Append(line, &write_error) &&
               writer.Append("\n", &write_error) &&
               (!writer.streams() || std::fflush(stdout) == 0);
      },
      &error);
  if (const int signal_number = g_stop_signal.load()) {
    writer.Abort();
    std::cerr << "odocal batch: interrupted by signal " << signal_number << "; "
              << command.jsonl_path << " left as it was\n";
    return 128 + signal_number;
  }
  if (!all_written || !writer.Commit(&error)) {
    writer.Abort();
    std::cerr << "odocal: "
              << PrintableText(write_error.empty() ? error : write_error)
              << "\n";
    return kExitInput;
  }
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  if (progress) {
    PrintSummary(n,
                 failed,
                 command.options.NumWorkers(todo.size()),
                 elapsed_s,
                 command.jsonl_path);
  }
  return failed == 0 ? kExitOk : kExitEstimation;
}

}  // namespace odocal::apps
