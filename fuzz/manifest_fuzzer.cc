// libFuzzer target: the dataset.yaml loader (ParseManifest, the yaml-cpp
// walk behind LoadDataset) on arbitrary text. The manifest's directory holds
// a few valid CSVs (cw-01.csv, ccw-01.csv, loop-01-gt.csv) so that inputs
// can reach the CSV loading and the commanded-count generation. Must never
// crash, hang, leak or let an exception escape.
#include <stdlib.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "odocal/dataset.h"
#include "odocal/io/manifest_parser.h"

namespace {

std::string* g_dir = nullptr;

void Write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  char pattern[] = "/tmp/odocal-manifest-fuzz-XXXXXX";
  const char* dir = ::mkdtemp(pattern);
  if (dir == nullptr) abort();
  g_dir = new std::string(dir);
  const std::string encoders =
      "t_s,left_ticks,right_ticks\n0,0,0\n0.1,10,12\n0.2,25,20\n0.3,65530,3\n";
  Write(*g_dir + "/cw-01.csv", encoders);
  Write(*g_dir + "/ccw-01.csv", encoders);
  Write(*g_dir + "/loop-01-gt.csv",
        "t_s,x_m,y_m,yaw_rad\n0,0,0,0\n0.1,0.1,0,0.01\n0.2,0.2,0.01,0.02\n");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  odocal::Dataset dataset;
  std::string error;
  odocal::internal::ParseManifest(
      text, *g_dir, "dataset.yaml", &dataset, &error);
  return 0;
}
