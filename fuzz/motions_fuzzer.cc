// libFuzzer target: the relative-motions dataset kind (io/motion_log.h and
// the manifest's relative_motions runs, docs/datasets.md). The first byte
// picks what the rest is: 'm' a dataset.yaml, parsed with a directory that
// holds a valid lidar log (lidar.csv) and a valid gyro log (gyro.csv);
// anything else a motions CSV, written to the directory as fuzz.csv and
// loaded through a fixed manifest that names it for two runs (so that the
// log is read once and shared). Must never crash, hang, leak or let an
// exception escape.
#include <stdlib.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "odocal/dataset.h"
#include "odocal/io/manifest_parser.h"

namespace {

std::string* g_dir = nullptr;

void Write(const std::string& path, const char* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
}

void Write(const std::string& path, const std::string& text) {
  Write(path, text.data(), text.size());
}

const char kCsvManifest[] =
    "format: odocal/1\n"
    "robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385}\n"
    "experiment: {type: relative_motions}\n"
    "runs:\n"
    "  - {id: a, motions: fuzz.csv}\n"
    "  - {id: b, motions: ./fuzz.csv}\n";

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  char pattern[] = "/tmp/odocal-motions-fuzz-XXXXXX";
  const char* dir = ::mkdtemp(pattern);
  if (dir == nullptr) abort();
  g_dir = new std::string(dir);
  Write(*g_dir + "/lidar.csv",
        "t_s,dt_s,left_rad,right_rad,dx_m,dy_m,dyaw_rad\n"
        "0,0.8,2.0,2.2,0.15,0.004,0.05\n0.8,0.8,2.1,1.9,0.15,-0.003,-0.03\n");
  Write(*g_dir + "/gyro.csv",
        "dt_s,left_rad,right_rad,dyaw_rad\n0.8,2.0,2.2,0.05\n0.8,-1,1,0.4\n");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const char* text = reinterpret_cast<const char*>(data) + 1;
  odocal::Dataset dataset;
  std::string error;
  if (data[0] == 'm') {
    odocal::internal::ParseManifest(
        std::string(text, size - 1), *g_dir, "dataset.yaml", &dataset, &error);
    return 0;
  }
  Write(*g_dir + "/fuzz.csv", text, size - 1);
  odocal::internal::ParseManifest(
      kCsvManifest, *g_dir, "dataset.yaml", &dataset, &error);
  if (!dataset.runs.empty() && !dataset.runs[0].motions.empty()) {
    // Loaded: what the writer makes of it must load back.
    const std::string out = *g_dir + "/round-trip";
    if (odocal::WriteDataset(dataset, out, &error)) {
      odocal::Dataset loaded;
      if (!odocal::LoadDataset(out, &loaded, &error)) abort();
    }
  }
  return 0;
}
