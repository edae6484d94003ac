// refinement_study: the measurements behind the choices of docs/refinement.md,
// on the bundled OptiOdom recordings (datasets/optiodom).
//
//   refinement_study segmentation DATASETS_DIR
//     Leave-one-recording-out: for each segmentation (max distance, max turn)
//     calibrate E_b, E_d, E_s from the trajectory residuals of the other five
//     recordings and print the left-out recording's final position error
//     (max over its runs of |p_odometry - p_ground_truth| at the last sample,
//     OptiOdom's "max final position error"), beside nominal and the
//     authors' published OptiOdom figure of that recording.
//
//   refinement_study marker DATASETS_DIR SEGMENT_DISTANCE_M
//     The marker offset (RefinementOptions::estimate_sensor_mount): per
//     recording the offset fitted to it alone, then leave-one-recording-out
//     (segments of SEGMENT_DISTANCE_M, 0 = rest to rest) without and with the
//     option: the left-out max final position error, its ratio to the
//     published OptiOdom fit of that recording, the median and worst ratio.
//
// Not a test (it asserts nothing) and not a benchmark (it times nothing).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "glog/logging.h"
#include "odocal/closed_form.h"
#include "odocal/dataset.h"
#include "odocal/odometry.h"
#include "odocal/refinement.h"

namespace {

const char* const kRecordings[] = {"square/230620202042",
                                   "square/230620202317",
                                   "square/231220200040",
                                   "circular/231220200121",
                                   "circular/250620202104",
                                   "free/020120212354"};

double MaxFinalPositionError(const odocal::Dataset& dataset,
                             const odocal::RobotParams& robot) {
  double worst = 0.0;
  for (const auto& run : dataset.runs) {
    const odocal::Pose2 end = odocal::IntegrateOdometry(robot, run.encoders);
    const odocal::Pose2& truth = run.ground_truth.back().T_w_b;
    worst =
        std::max(worst, std::hypot(end.x_m - truth.x_m, end.y_m - truth.y_m));
  }
  return worst;
}

// Published OptiOdom max final position error per recording.
std::map<std::string, double> Published(const std::string& path) {
  std::map<std::string, double> out;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (cells.size() > 17 && cells[0] == "optiodom") {
      out[cells[1]] = std::stod(cells[17]);
    }
  }
  return out;
}

odocal::Dataset Merge(const std::vector<odocal::Dataset>& parts) {
  odocal::Dataset merged = parts.front();
  merged.name = "merged";
  merged.type = odocal::ExperimentType::kTrajectories;
  merged.runs.clear();
  for (const auto& part : parts) {
    for (auto run : part.runs) {
      run.id = part.name + "/" + run.id;
      merged.runs.push_back(std::move(run));
    }
  }
  return merged;
}

// The six recordings; empty (and a line on stderr) when one fails to load.
std::vector<odocal::Dataset> LoadRecordings(const std::string& dir) {
  std::vector<odocal::Dataset> recordings;
  for (const char* name : kRecordings) {
    odocal::Dataset dataset;
    std::string error;
    if (!odocal::LoadDataset(dir + "/optiodom/" + name, &dataset, &error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return {};
    }
    recordings.push_back(std::move(dataset));
  }
  return recordings;
}

// Refines from every recording but recordings[out], merged; false (and a
// line on stderr) when it fails or is not usable.
bool LeaveOneOut(const std::vector<odocal::Dataset>& recordings,
                 size_t out,
                 const odocal::RefinementOptions& options,
                 odocal::RefinementResult* result) {
  std::vector<odocal::Dataset> train;
  for (size_t i = 0; i < recordings.size(); ++i) {
    if (i != out) train.push_back(recordings[i]);
  }
  std::string error;
  if (!odocal::RefineCalibration(
          Merge(train), options, odocal::ErrorParams(), result, &error) ||
      !result->usable) {
    std::fprintf(stderr,
                 "refinement failed: %s %s\n",
                 error.c_str(),
                 result->reason.c_str());
    return false;
  }
  return true;
}

int Segmentation(const std::string& dir) {
  const std::vector<odocal::Dataset> recordings = LoadRecordings(dir);
  if (recordings.empty()) return 3;
  const auto published = Published(dir + "/optiodom/published-results.csv");
  std::printf("%-18s", "segmentation");
  for (const auto& r : recordings) std::printf(" %13s", r.name.c_str());
  std::printf(" %9s\n", "mean");
  const auto print_row = [&](const char* label, const std::vector<double>& v) {
    std::printf("%-18s", label);
    double sum = 0.0;
    for (double x : v) {
      std::printf(" %10.2f mm", 1e3 * x);
      sum += x;
    }
    std::printf(" %6.2f mm\n", 1e3 * sum / v.size());
  };
  std::vector<double> nominal, paper;
  for (const auto& r : recordings) {
    nominal.push_back(MaxFinalPositionError(r, r.robot));
    paper.push_back(published.count(r.name) ? published.at(r.name) : NAN);
  }
  print_row("nominal", nominal);
  print_row("OptiOdom (paper)", paper);
  const double kInf = 1e9;
  const struct {
    double distance_m, turn_rad;
  } candidates[] = {{0.25, kInf},
                    {0.5, kInf},
                    {1.0, kInf},
                    {2.0, kInf},
                    {4.0, kInf},
                    {kInf, kInf},
                    {kInf, M_PI / 4},
                    {kInf, M_PI / 2},
                    {kInf, M_PI},
                    {1.0, M_PI / 2},
                    {1.0, M_PI},
                    {2.0, M_PI}};
  for (const auto& c : candidates) {
    std::vector<double> errors;
    for (size_t out = 0; out < recordings.size(); ++out) {
      odocal::RefinementOptions options;
      options.segmentation.max_distance_m = c.distance_m;
      options.segmentation.max_turn_rad = c.turn_rad;
      odocal::RefinementResult result;
      if (!LeaveOneOut(recordings, out, options, &result)) return 4;
      errors.push_back(
          MaxFinalPositionError(recordings[out], result.corrected));
    }
    char label[64];
    std::snprintf(label,
                  sizeof(label),
                  "%s m, %s rad",
                  c.distance_m >= kInf
                      ? "inf"
                      : std::to_string(c.distance_m).substr(0, 4).c_str(),
                  c.turn_rad >= kInf
                      ? "inf"
                      : std::to_string(c.turn_rad).substr(0, 4).c_str());
    print_row(label, errors);
  }
  // The default before the sensor mount and clock were estimated (the
  // ground truth taken as the base itself, on the wheels' clock), and each
  // of the two alone.
  const struct {
    const char* label;
    bool mount;
    double max_clock_offset_s;
  } alignments[] = {{"inf, identity, 0 s", false, 0.0},
                    {"inf, mount, 0 s", true, 0.0},
                    {"inf, identity, clock", false, 5.0}};
  for (const auto& a : alignments) {
    std::vector<double> errors;
    for (size_t out = 0; out < recordings.size(); ++out) {
      odocal::RefinementOptions options;
      options.estimate_sensor_mount = a.mount;
      options.max_clock_offset_s = a.max_clock_offset_s;
      odocal::RefinementResult result;
      if (!LeaveOneOut(recordings, out, options, &result)) return 4;
      errors.push_back(
          MaxFinalPositionError(recordings[out], result.corrected));
    }
    print_row(a.label, errors);
  }
  return 0;
}

// Train on each recording alone (rows), evaluate on each (columns).
int CrossMatrix(const std::string& dir,
                double distance_m,
                double turn_rad,
                int min_segments) {
  const std::vector<odocal::Dataset> recordings = LoadRecordings(dir);
  if (recordings.empty()) return 3;
  std::printf("%-14s", "train \\ test");
  for (const auto& r : recordings) std::printf(" %12s", r.name.c_str());
  std::printf("   E_b       E_d       E_s\n");
  for (const auto& train : recordings) {
    odocal::RefinementOptions options;
    options.segmentation.max_distance_m = distance_m;
    options.segmentation.max_turn_rad = turn_rad;
    options.segmentation.min_segments = min_segments;
    odocal::RefinementResult result;
    std::string error;
    if (!odocal::RefineCalibration(
            Merge({train}), options, odocal::ErrorParams(), &result, &error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 4;
    }
    std::printf("%-14s", train.name.c_str());
    for (const auto& test : recordings) {
      std::printf(" %9.2f mm",
                  1e3 * MaxFinalPositionError(test, result.corrected));
    }
    std::printf("   %.5f %.5f %.5f %s\n",
                result.e_b,
                result.e_d,
                result.e_s,
                result.usable ? "" : result.reason.c_str());
  }
  return 0;
}

// Calibrated on circular + free, evaluated on the squares, beside nominal
// and UMBmark (x form) calibrated on each of the other squares.
int Transfer(const std::string& dir, double distance_m) {
  std::vector<odocal::Dataset> recordings;
  for (const char* name : kRecordings) {
    odocal::Dataset dataset;
    std::string error;
    if (!odocal::LoadDataset(dir + "/optiodom/" + name, &dataset, &error))
      return 3;
    recordings.push_back(std::move(dataset));
  }
  odocal::RefinementOptions options;
  options.segmentation.max_distance_m = distance_m;
  odocal::RefinementResult refined;
  std::string error;
  odocal::RefineCalibration(
      Merge({recordings[3], recordings[4], recordings[5]}),
      options,
      odocal::ErrorParams(),
      &refined,
      &error);
  std::printf("refined(circular+free): E_b %.5f E_d %.5f E_s %.5f\n",
              refined.e_b,
              refined.e_d,
              refined.e_s);
  for (int test = 0; test < 3; ++test) {
    // The authors' own OptiOdom calibrations of the circular and free
    // recordings (published-results.csv), applied to this square.
    const double published[3][3] = {{0.201499, 0.083402, 0.083462},
                                    {0.200842, 0.083342, 0.083378},
                                    {0.201041, 0.083475, 0.083531}};
    for (const auto& p : published) {
      odocal::RobotParams robot = recordings[test].robot;
      robot.wheelbase_m = p[0];
      robot.wheel_diameter_right_m = p[1];
      robot.wheel_diameter_left_m = p[2];
      std::printf("  [paper's OptiOdom b=%.6f: %.2f mm]",
                  p[0],
                  1e3 * MaxFinalPositionError(recordings[test], robot));
    }
    std::printf("\n");
    std::printf(
        "%s: nominal %.2f mm, refined %.2f mm",
        recordings[test].name.c_str(),
        1e3 * MaxFinalPositionError(recordings[test], recordings[test].robot),
        1e3 * MaxFinalPositionError(recordings[test], refined.corrected));
    for (int train = 0; train < 3; ++train) {
      odocal::ReturnErrors errors;
      odocal::ClosedFormEstimate estimate;
      if (!odocal::ComputeReturnErrors(recordings[train], &errors, &error) ||
          !odocal::EstimateClosedForm(odocal::ClosedFormMethod::kUmbmark,
                                      errors,
                                      recordings[train].side_m,
                                      recordings[train].robot,
                                      &estimate,
                                      &error)) {
        return 4;
      }
      std::printf(
          ", umbmark(%s) %.2f mm",
          recordings[train].name.c_str(),
          1e3 * MaxFinalPositionError(recordings[test], estimate.corrected));
    }
    std::printf("\n");
  }
  return 0;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int SensorMount(const std::string& dir, double distance_m) {
  const std::vector<odocal::Dataset> recordings = LoadRecordings(dir);
  if (recordings.empty()) return 3;
  const auto published = Published(dir + "/optiodom/published-results.csv");
  odocal::RefinementOptions base;
  if (distance_m > 0.0) base.segmentation.max_distance_m = distance_m;
  std::printf("in-sample offset per recording (x_m, y_m, yaw_deg +- std):\n");
  for (const auto& r : recordings) {
    odocal::RefinementOptions options = base;
    options.estimate_sensor_mount = true;
    odocal::RefinementResult result;
    std::string error;
    odocal::RefineCalibration(
        Merge({r}), options, odocal::ErrorParams(), &result, &error);
    const auto& o = result.sensor_mount;
    const auto& s = result.sensor_mount_std;
    std::printf(
        "  %s: %s (%.4f +- %.4f, %.4f +- %.4f, %.3f +- %.3f deg) E_b %.6f "
        "E_d %.6f %s\n",
        r.name.c_str(),
        result.sensor_mount_estimated ? "estimated" : "held",
        o.x_m,
        s.x_m,
        o.y_m,
        s.y_m,
        o.yaw_rad * 180.0 / M_PI,
        s.yaw_rad * 180.0 / M_PI,
        result.e_b,
        result.e_d,
        result.sensor_mount_reason.c_str());
  }
  for (bool with : {false, true}) {
    std::printf("leave-one-out, %s the marker offset:\n",
                with ? "with" : "without");
    std::vector<double> ratios;
    for (size_t out = 0; out < recordings.size(); ++out) {
      odocal::RefinementOptions options = base;
      options.estimate_sensor_mount = with;
      odocal::RefinementResult result;
      if (!LeaveOneOut(recordings, out, options, &result)) return 4;
      const double err =
          MaxFinalPositionError(recordings[out], result.corrected);
      const std::string& name = recordings[out].name;
      const double paper = published.count(name) ? published.at(name) : NAN;
      ratios.push_back(err / paper);
      std::printf(
          "  %s: %.2f mm (published %.2f mm, ratio %.3f) E_b %.6f E_d %.6f "
          "offset %s (%.4f, %.4f m, %.3f deg) %s\n",
          name.c_str(),
          1e3 * err,
          1e3 * paper,
          err / paper,
          result.e_b,
          result.e_d,
          result.sensor_mount_estimated ? "estimated" : "held",
          result.sensor_mount.x_m,
          result.sensor_mount.y_m,
          result.sensor_mount.yaw_rad * 180.0 / M_PI,
          result.sensor_mount_reason.c_str());
    }
    std::printf("  median ratio %.3f, worst %.3f\n",
                Median(ratios),
                *std::max_element(ratios.begin(), ratios.end()));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  if (argc == 3 && std::string(argv[1]) == "segmentation") {
    return Segmentation(argv[2]);
  }
  if (argc == 4 && std::string(argv[1]) == "marker") {
    return SensorMount(argv[2], std::stod(argv[3]));
  }
  if (argc == 4 && std::string(argv[1]) == "transfer") {
    return Transfer(argv[2], std::stod(argv[3]));
  }
  if ((argc == 5 || argc == 6) && std::string(argv[1]) == "cross") {
    return CrossMatrix(argv[2],
                       std::stod(argv[3]),
                       std::stod(argv[4]),
                       argc == 6 ? std::stoi(argv[5])
                                 : odocal::SegmentationOptions().min_segments);
  }
  std::fprintf(stderr, "usage: refinement_study segmentation DATASETS_DIR\n");
  return 2;
}
