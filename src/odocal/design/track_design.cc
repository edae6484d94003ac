#include "odocal/track_design.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "ceres/ceres.h"
#include "glog/logging.h"
#include "nlohmann/json.hpp"
#include "odocal/closed_form.h"
#include "odocal/core/count_increments.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/dataset.h"
#include "odocal/io/csv.h"
#include "odocal/methods.h"
#include "odocal/refine/residuals/end_pose_residual.h"
#include "odocal/refinement.h"
#include "odocal/simulation.h"
#include "odocal/util/svg_plot.h"

namespace odocal {
namespace {

constexpr char kRefined[] = "refined";

bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

bool LoadNoiseTable(const std::string& path,
                    std::vector<std::pair<double, double>>* table,
                    std::string* error) {
  internal::CsvOptions csv_options;
  csv_options.skip_comments_and_blank_lines = true;
  internal::CsvTable csv;
  if (!internal::ReadCsvFile(path, csv_options, &csv, error) ||
      !internal::CheckCsvHeader(csv, {"side_m", "std_m"}, error)) {
    return false;
  }
  if (csv.rows.empty()) {
    return Fail(error,
                path + ":" + std::to_string(csv.header_line) +
                    ": the noise table has no rows");
  }
  std::vector<std::pair<double, double>> points;
  for (const internal::CsvRow& row : csv.rows) {
    const std::string where = internal::CsvLocation(csv, row);
    double side_m = 0.0;
    double std_m = 0.0;
    if (!internal::CsvFiniteDouble(csv, row, 0, "side_m", &side_m, error) ||
        !internal::CsvFiniteDouble(csv, row, 1, "std_m", &std_m, error)) {
      return false;
    }
    if (!(side_m > 0.0)) return Fail(error, where + "side_m: must be > 0");
    if (!(std_m >= 0.0)) return Fail(error, where + "std_m: must be >= 0");
    if (!points.empty() && !(side_m > points.back().first)) {
      return Fail(error,
                  where +
                      "side_m: must be larger than the previous "
                      "row's (rows sorted by side, no repeats)");
    }
    points.emplace_back(side_m, std_m);
  }
  *table = std::move(points);
  return true;
}

// SplitMix64's finaliser: a bijective 64-bit mixer.
uint64_t Mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The seed of one (side, trial) pair: depends on the user seed, the side's
// value (not its position in the list) and the trial index only.
uint64_t TrialSeed(uint64_t seed, double side_m, int trial) {
  uint64_t side_bits = 0;
  std::memcpy(&side_bits, &side_m, sizeof(side_bits));
  return Mix64(Mix64(Mix64(seed) ^ side_bits) ^ static_cast<uint64_t>(trial));
}

// The actual robot in the avg parameterisation of WheelScalesFromErrors.
ErrorParams AvgParameterisation(const RobotParams& nominal,
                                const ErrorParams& truth,
                                DiameterModel model) {
  const RobotParams actual = ApplyErrors(nominal, truth, model);
  ErrorParams avg;
  avg.e_b = actual.wheelbase_m / nominal.wheelbase_m;
  avg.e_d = actual.wheel_diameter_right_m / actual.wheel_diameter_left_m;
  avg.e_s = actual.MeanDiameterM() / nominal.MeanDiameterM();
  return avg;
}

// What one method gave in one trial.
struct MethodOutcome {
  bool ok = false;
  double e_b = 0.0;
  double e_d = 0.0;
  ValidationError validation;
  std::string error;
};

struct TrialOutcome {
  std::vector<MethodOutcome> methods;  // In the study's method order.
};

class TrialRunner {
 public:
  // 'methods' are known names (DesignOptions::IsValid).
  TrialRunner(const DesignOptions& options,
              const std::vector<std::string>& methods)
      : options_(options) {
    for (const std::string& name : methods) {
      Method method;
      CHECK(ParseMethod(name, &method)) << name;
      methods_.push_back(method);
    }
  }

  TrialOutcome Run(double side_m, int trial) const {
    TrialOutcome outcome;
    outcome.methods.resize(methods_.size());
    SimulationOptions sim;
    sim.nominal = options_.robot;
    sim.errors = options_.errors;
    sim.diameter_model = options_.diameter_model;
    sim.side_m = side_m;
    sim.runs_per_direction = options_.runs_per_direction;
    sim.speed_mps = options_.speed_mps;
    sim.dt_s = options_.dt_s;
    sim.slip_std = options_.slip_std;
    sim.endpoint_std_m = options_.noise.EndpointStdM(side_m);
    sim.yaw_std_rad = -1.0;  // The final yaw is not measured.
    sim.seed = TrialSeed(options_.seed, side_m, trial);
    Dataset dataset;
    std::string error;
    if (!SimulateUmbmark(sim, &dataset, &error)) {
      for (MethodOutcome& out : outcome.methods) out.error = error;
      return outcome;
    }
    const MethodInputs inputs = PrepareMethodInputs(dataset);
    for (size_t m = 0; m < methods_.size(); ++m) {
      MethodOutcome& out = outcome.methods[m];
      if (!inputs.return_errors) {
        out.error = inputs.no_return_errors_reason;
        continue;
      }
      // What `odocal calibrate --methods=NAME` does with the default
      // refinement options (kGlobal: the given start plus a coarse grid over
      // the parameter box, which matters on large squares where the closed
      // forms start far from the truth).
      const MethodEstimate estimate =
          Estimate(methods_[m], inputs, RefinementOptions());
      if (!estimate.usable) {
        out.error = estimate.method + ": " + estimate.reason;
        continue;
      }
      out.e_b = estimate.e_b;
      out.e_d = estimate.e_d;
      const RobotParams& corrected = estimate.corrected;
      out.ok = true;
      out.validation = ComputeValidationError(options_.robot,
                                              options_.errors,
                                              options_.diameter_model,
                                              corrected,
                                              options_.validation_side_m,
                                              options_.speed_mps,
                                              options_.dt_s);
    }
    return outcome;
  }

 private:
  const DesignOptions& options_;
  std::vector<Method> methods_;
};

// Reduces the outcomes of one side, in trial order.
std::vector<MethodStats> ReduceSide(const std::vector<std::string>& methods,
                                    const ErrorParams& truth,
                                    const TrialOutcome* outcomes,
                                    int trials) {
  std::vector<MethodStats> stats(methods.size());
  for (size_t m = 0; m < methods.size(); ++m) {
    MethodStats& s = stats[m];
    s.method = methods[m];
    double sum_b = 0.0, sum_d = 0.0, sum_b2 = 0.0, sum_d2 = 0.0;
    double sum_cw = 0.0, sum_ccw = 0.0, sum_mean = 0.0;
    int n = 0;
    for (int t = 0; t < trials; ++t) {
      const MethodOutcome& o = outcomes[t].methods[m];
      if (!o.ok) {
        if (s.failures == 0) s.first_failure = o.error;
        ++s.failures;
        continue;
      }
      const double db = o.e_b - truth.e_b;
      const double dd = o.e_d - truth.e_d;
      sum_b += db;
      sum_d += dd;
      sum_b2 += db * db;
      sum_d2 += dd * dd;
      sum_cw += o.validation.cw_m;
      sum_ccw += o.validation.ccw_m;
      sum_mean += o.validation.MeanM();
      ++n;
    }
    if (n == 0) continue;
    s.e_b_bias = sum_b / n;
    s.e_d_bias = sum_d / n;
    s.e_b_rmse = std::sqrt(sum_b2 / n);
    s.e_d_rmse = std::sqrt(sum_d2 / n);
    s.validation_error_m = sum_mean / n;
    s.validation_error_cw_m = sum_cw / n;
    s.validation_error_ccw_m = sum_ccw / n;
  }
  return stats;
}

}  // namespace

double NoiseModel::EndpointStdM(double side_m) const {
  if (type == Type::kLinear) return std_per_m * side_m;
  const std::vector<std::pair<double, double>>& points =
      type == Type::kPaper && table.empty() ? PaperNoiseModel().table : table;
  CHECK(!points.empty()) << "table noise model without points";
  if (side_m <= points.front().first) {
    return points.front().second * side_m / points.front().first;
  }
  if (side_m >= points.back().first) {
    return points.back().second * side_m / points.back().first;
  }
  for (size_t i = 1; i < points.size(); ++i) {
    if (side_m <= points[i].first) {
      const double fraction = (side_m - points[i - 1].first) /
                              (points[i].first - points[i - 1].first);
      return points[i - 1].second +
             fraction * (points[i].second - points[i - 1].second);
    }
  }
  return points.back().second;  // Unreachable.
}

bool NoiseModel::IsValid(std::string* error) const {
  if (type == Type::kLinear) {
    if (!(std_per_m >= 0.0) || !std::isfinite(std_per_m)) {
      return Fail(error,
                  "noise: linear std per metre must be a finite number >= 0");
    }
    return true;
  }
  if (type == Type::kPaper && table.empty()) return true;
  if (table.empty()) return Fail(error, "noise: the table has no points");
  for (size_t i = 0; i < table.size(); ++i) {
    if (!(table[i].first > 0.0) || !std::isfinite(table[i].first) ||
        !(table[i].second >= 0.0) || !std::isfinite(table[i].second)) {
      return Fail(error,
                  "noise: table point " + std::to_string(i + 1) +
                      ": side must be > 0 and std >= 0");
    }
    if (i > 0 && !(table[i].first > table[i - 1].first)) {
      return Fail(error, "noise: table sides must be strictly increasing");
    }
  }
  return true;
}

NoiseModel PaperNoiseModel() {
  NoiseModel model;
  model.type = NoiseModel::Type::kPaper;
  model.table = {{1.0, 0.057}, {2.0, 0.122}, {3.0, 0.229}, {4.0, 0.293}};
  model.spec = "paper";
  return model;
}

bool ParseNoiseModel(const std::string& spec,
                     NoiseModel* model,
                     std::string* error) {
  CHECK(model != nullptr);
  if (spec == "paper") {
    *model = PaperNoiseModel();
    return true;
  }
  const std::string linear = "linear:";
  const std::string table = "table:";
  if (spec.rfind(linear, 0) == 0) {
    double std_per_m = 0.0;
    if (!internal::ParseFiniteDouble(spec.substr(linear.size()), &std_per_m) ||
        std_per_m < 0.0) {
      return Fail(error,
                  "noise: linear:STD_PER_M needs a finite number >= 0, "
                  "got \"" +
                      spec.substr(linear.size()) + "\"");
    }
    NoiseModel out;
    out.type = NoiseModel::Type::kLinear;
    out.std_per_m = std_per_m;
    out.spec = spec;
    *model = out;
    return true;
  }
  if (spec.rfind(table, 0) == 0) {
    const std::string path = spec.substr(table.size());
    if (path.empty()) return Fail(error, "noise: table:FILE needs a file");
    NoiseModel out;
    out.type = NoiseModel::Type::kTable;
    out.spec = spec;
    if (!LoadNoiseTable(path, &out.table, error)) return false;
    *model = out;
    return true;
  }
  return Fail(error,
              "noise: expected paper, linear:STD_PER_M or table:FILE, "
              "got \"" +
                  spec + "\"");
}

bool DesignOptions::IsValid(std::string* error) const {
  std::string robot_error;
  if (!robot.IsValid(&robot_error)) return Fail(error, "robot: " + robot_error);
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(speed_mps)) return Fail(error, "speed_mps: must be > 0");
  if (!positive(dt_s)) return Fail(error, "dt_s: must be > 0");
  if (sides_m.empty()) return Fail(error, "sides_m: no side given");
  std::set<double> seen;
  for (double side_m : sides_m) {
    if (!positive(side_m))
      return Fail(error, "sides_m: every side must be > 0");
    if (!seen.insert(side_m).second) {
      return Fail(error, "sides_m: a side is given twice");
    }
  }
  if (runs_per_direction < 1)
    return Fail(error, "runs_per_direction: must be >= 1");
  if (!positive(errors.e_b)) return Fail(error, "e_b: must be > 0");
  if (!positive(errors.e_d)) return Fail(error, "e_d: must be > 0");
  if (!positive(errors.e_s)) return Fail(error, "e_s: must be > 0");
  if (!noise.IsValid(error)) return false;
  if (!(slip_std >= 0.0) || !std::isfinite(slip_std)) {
    return Fail(error, "slip_std: must be a finite number >= 0");
  }
  if (trials < 1) return Fail(error, "trials: must be >= 1");
  std::set<std::string> unique;
  for (const std::string& method : methods) {
    if (!IsKnownMethod(method)) {
      return Fail(error, "methods: unknown method \"" + method + "\"");
    }
    if (!unique.insert(method).second) {
      return Fail(error, "methods: \"" + method + "\" given twice");
    }
  }
  if (!positive(validation_side_m)) {
    return Fail(error, "validation_side_m: must be > 0");
  }
  if (jobs < 1) return Fail(error, "jobs: must be >= 1");
  // Each side must simulate (same limits as SimulateUmbmark).
  SimulationOptions sim;
  sim.nominal = robot;
  sim.errors = errors;
  sim.runs_per_direction = runs_per_direction;
  sim.speed_mps = speed_mps;
  sim.dt_s = dt_s;
  for (double side_m : sides_m) {
    sim.side_m = side_m;
    if (!sim.IsValid(error)) return false;
  }
  sim.side_m = validation_side_m;
  if (!sim.IsValid(error)) return Fail(error, "validation square: " + *error);
  return true;
}

bool ComputeCramerRaoBound(const RobotParams& nominal,
                           const ErrorParams& truth,
                           DiameterModel diameter_model,
                           double side_m,
                           int runs_per_direction,
                           double speed_mps,
                           double dt_s,
                           double endpoint_std_m,
                           CramerRaoBound* bound,
                           std::string* error) {
  CHECK(bound != nullptr);
  if (!nominal.IsValid(error)) return false;
  if (!(side_m > 0.0) || !(speed_mps > 0.0) || !(dt_s > 0.0) ||
      runs_per_direction < 1 || !(endpoint_std_m >= 0.0) ||
      !std::isfinite(endpoint_std_m)) {
    return Fail(error,
                "crlb: side, speed, dt and runs must be positive and "
                "the endpoint std >= 0");
  }
  const ErrorParams avg = AvgParameterisation(nominal, truth, diameter_model);
  double parameters[kNumErrorParams];
  parameters[kWheelbaseRatio] = avg.e_b;
  parameters[kDiameterRatio] = avg.e_d;
  parameters[kScale] = avg.e_s;
  const double* parameter_blocks[] = {parameters};

  // J^T J over one run of each direction, from the refinement's own end-pose
  // residual (unit std: the whitening is applied below).
  double jtj[4] = {0, 0, 0, 0};
  for (Direction direction : {Direction::kCw, Direction::kCcw}) {
    auto increments =
        std::make_shared<const std::vector<internal::CountIncrement>>(
            internal::IncrementsFromLog(CommandedSquareCounts(
                nominal, side_m, direction, speed_mps, dt_s)));
    std::unique_ptr<ceres::CostFunction> cost(
        internal::EndPoseResidual::Create(increments,
                                          nominal,
                                          Pose2(),
                                          /*use_yaw=*/false,
                                          /*position_std_m=*/1.0,
                                          /*yaw_std_rad=*/1.0));
    double residuals[2];
    double jacobian[2 * kNumErrorParams];  // Row-major 2 x 3.
    double* jacobians[] = {jacobian};
    if (!cost->Evaluate(parameter_blocks, residuals, jacobians)) {
      return Fail(error, "crlb: the end-pose residual failed to evaluate");
    }
    for (int row = 0; row < 2; ++row) {
      const double* j = jacobian + row * kNumErrorParams;
      jtj[0] += j[kWheelbaseRatio] * j[kWheelbaseRatio];
      jtj[1] += j[kWheelbaseRatio] * j[kDiameterRatio];
      jtj[3] += j[kDiameterRatio] * j[kDiameterRatio];
    }
  }
  jtj[2] = jtj[1];
  for (double& v : jtj) v *= runs_per_direction;
  const double det = jtj[0] * jtj[3] - jtj[1] * jtj[2];
  if (!(det > 1e-12 * jtj[0] * jtj[3]) || !std::isfinite(det)) {
    return Fail(error,
                "crlb: the Fisher information of (E_b, E_d) is "
                "singular for side " +
                    std::to_string(side_m) + " m");
  }
  CramerRaoBound out;
  if (endpoint_std_m > 0.0) {
    const double inv_var = 1.0 / (endpoint_std_m * endpoint_std_m);
    const double var = endpoint_std_m * endpoint_std_m;
    for (int i = 0; i < 4; ++i) out.fisher[i] = jtj[i] * inv_var;
    out.covariance = {jtj[3] / det * var,
                      -jtj[1] / det * var,
                      -jtj[2] / det * var,
                      jtj[0] / det * var};
    out.e_b_std = std::sqrt(out.covariance[0]);
    out.e_d_std = std::sqrt(out.covariance[3]);
  }
  *bound = out;
  return true;
}

ValidationError ComputeValidationError(const RobotParams& nominal,
                                       const ErrorParams& truth,
                                       DiameterModel diameter_model,
                                       const RobotParams& controller,
                                       double side_m,
                                       double speed_mps,
                                       double dt_s) {
  const RobotParams actual = ApplyErrors(nominal, truth, diameter_model);
  const auto scales = internal::WheelScalesOf<double>(actual);
  ValidationError out;
  for (Direction direction : {Direction::kCw, Direction::kCcw}) {
    const std::vector<EncoderSample> log =
        CommandedSquareCounts(controller, side_m, direction, speed_mps, dt_s);
    const internal::Pose2T<double> end =
        internal::IntegrateIncrements(internal::IncrementsFromLog(log), scales);
    const double distance_m = std::hypot(end.x_m, end.y_m);
    (direction == Direction::kCw ? out.cw_m : out.ccw_m) = distance_m;
  }
  return out;
}

std::vector<std::pair<std::string, double>> RecommendSides(
    const std::vector<std::string>& methods,
    const std::vector<SideResult>& sides,
    int trials) {
  std::vector<std::pair<std::string, double>> recommended;
  for (size_t m = 0; m < methods.size(); ++m) {
    const SideResult* best = nullptr;
    const MethodStats* best_stats = nullptr;
    for (const SideResult& side : sides) {
      CHECK_EQ(side.methods.size(), methods.size());
      const MethodStats& stats = side.methods[m];
      if (!stats.HasStats(trials)) continue;
      if (best == nullptr ||
          stats.validation_error_m < best_stats->validation_error_m ||
          (stats.validation_error_m == best_stats->validation_error_m &&
           side.side_m < best->side_m)) {
        best = &side;
        best_stats = &stats;
      }
    }
    if (best != nullptr) recommended.emplace_back(methods[m], best->side_m);
  }
  return recommended;
}

bool DesignTrack(const DesignOptions& options,
                 DesignResult* result,
                 std::string* error,
                 const DesignProgress& progress) {
  CHECK(result != nullptr);
  if (!options.IsValid(error)) return false;
  DesignResult out;
  out.trials = options.trials;
  out.validation_side_m = options.validation_side_m;
  out.methods = options.methods.empty() ? KnownMethodNames() : options.methods;
  out.uncalibrated = ComputeValidationError(options.robot,
                                            options.errors,
                                            options.diameter_model,
                                            options.robot,
                                            options.validation_side_m,
                                            options.speed_mps,
                                            options.dt_s);

  for (double side_m : options.sides_m) {
    SideResult side;
    side.side_m = side_m;
    side.endpoint_std_m = options.noise.EndpointStdM(side_m);
    if (!ComputeCramerRaoBound(options.robot,
                               options.errors,
                               options.diameter_model,
                               side_m,
                               options.runs_per_direction,
                               options.speed_mps,
                               options.dt_s,
                               side.endpoint_std_m,
                               &side.crlb,
                               error)) {
      return false;
    }
    out.sides.push_back(side);
  }

  const int num_sides = static_cast<int>(options.sides_m.size());
  const int total = num_sides * options.trials;
  std::vector<TrialOutcome> outcomes(total);
  const TrialRunner runner(options, out.methods);
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::mutex mutex;
  std::condition_variable finished_one;
  const auto work = [&]() {
    for (int task = next++; task < total; task = next++) {
      const int side_index = task / options.trials;
      const int trial = task % options.trials;
      outcomes[task] = runner.Run(options.sides_m[side_index], trial);
      {
        std::lock_guard<std::mutex> lock(mutex);
        ++done;
      }
      finished_one.notify_one();
    }
  };
  const int jobs = std::min(options.jobs, total);
  std::vector<std::thread> workers;
  for (int j = 0; j < jobs; ++j) workers.emplace_back(work);
  int reported = -1;
  {
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      finished_one.wait_for(lock, std::chrono::milliseconds(100), [&] {
        return done.load() != reported;
      });
      const int now = done.load();
      if (progress && now != reported) {
        lock.unlock();
        progress(now, total);
        lock.lock();
      }
      reported = now;
      if (now == total) break;
    }
  }
  for (std::thread& worker : workers) worker.join();

  for (int s = 0; s < num_sides; ++s) {
    out.sides[s].methods =
        ReduceSide(out.methods,
                   options.errors,
                   outcomes.data() + size_t(s) * size_t(options.trials),
                   options.trials);
  }
  out.recommended = RecommendSides(out.methods, out.sides, out.trials);
  *result = std::move(out);
  return true;
}

std::string DesignResultToJson(const DesignResult& result,
                               const DesignOptions& options) {
  using Json = nlohmann::ordered_json;
  Json json;
  json["format"] = "odocal-design/1";
  json["trials"] = result.trials;
  json["robot"] = {
      {"wheel_diameter_left_m", options.robot.wheel_diameter_left_m},
      {"wheel_diameter_right_m", options.robot.wheel_diameter_right_m},
      {"wheelbase_m", options.robot.wheelbase_m},
      {"counts_per_rev", options.robot.counts_per_rev}};
  json["speed_mps"] = options.speed_mps;
  json["dt_s"] = options.dt_s;
  json["truth"] = {{"E_b", options.errors.e_b}, {"E_d", options.errors.e_d}};
  json["diameter_model"] = DiameterModelName(options.diameter_model);
  json["runs_per_direction"] = options.runs_per_direction;
  json["noise"] = options.noise.spec;
  json["slip_std"] = options.slip_std;
  json["seed"] = options.seed;
  json["validation_side_m"] = result.validation_side_m;
  json["methods"] = result.methods;
  json["uncalibrated"] = {
      {"validation_error_m", result.uncalibrated.MeanM()},
      {"validation_error_cw_m", result.uncalibrated.cw_m},
      {"validation_error_ccw_m", result.uncalibrated.ccw_m}};
  Json sides = Json::array();
  for (const SideResult& side : result.sides) {
    Json s;
    s["side_m"] = side.side_m;
    s["endpoint_std_m"] = side.endpoint_std_m;
    s["crlb"] = {{"E_b_std", side.crlb.e_b_std},
                 {"E_d_std", side.crlb.e_d_std}};
    Json methods = Json::object();
    for (const MethodStats& stats : side.methods) {
      Json m;
      if (stats.HasStats(result.trials)) {
        m["E_b_rmse"] = stats.e_b_rmse;
        m["E_d_rmse"] = stats.e_d_rmse;
        m["E_b_bias"] = stats.e_b_bias;
        m["E_d_bias"] = stats.e_d_bias;
        m["validation_error_m"] = stats.validation_error_m;
        m["validation_error_cw_m"] = stats.validation_error_cw_m;
        m["validation_error_ccw_m"] = stats.validation_error_ccw_m;
      } else {
        for (const char* key : {"E_b_rmse",
                                "E_d_rmse",
                                "E_b_bias",
                                "E_d_bias",
                                "validation_error_m",
                                "validation_error_cw_m",
                                "validation_error_ccw_m"}) {
          m[key] = nullptr;
        }
      }
      m["failures"] = stats.failures;
      if (stats.failures > 0) m["first_failure"] = stats.first_failure;
      methods[stats.method] = m;
    }
    s["methods"] = methods;
    sides.push_back(s);
  }
  json["sides"] = sides;
  Json recommended = Json::object();
  for (const auto& [method, side_m] : result.recommended) {
    recommended[method] = side_m;
  }
  json["recommended"] = recommended;
  // Invalid UTF-8 in names or ids is replaced, not thrown on (no exception
  // crosses the API).
  return json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string DesignReportSvg(const DesignResult& result) {
  using internal::SvgPanel;
  using internal::SvgSeries;
  std::vector<double> sides;
  for (const SideResult& side : result.sides) sides.push_back(side.side_m);
  const bool log_x = !sides.empty() &&
                     *std::max_element(sides.begin(), sides.end()) >=
                         10.0 * *std::min_element(sides.begin(), sides.end());
  char validation_side[32];
  std::snprintf(
      validation_side, sizeof(validation_side), "%g", result.validation_side_m);
  SvgPanel validation{
      std::string("Validation error on the ") + validation_side + " m square",
      "calibration square side L (m)",
      "mean CW/CCW final position error (m)",
      log_x,
      true,
      {}};
  SvgPanel e_b{"E_b RMSE (dashed: Cramer-Rao bound)",
               "square side L (m)",
               "RMSE of E_b",
               log_x,
               true,
               {}};
  SvgPanel e_d{"E_d RMSE (dashed: Cramer-Rao bound)",
               "square side L (m)",
               "RMSE of E_d",
               log_x,
               true,
               {}};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (size_t m = 0; m < result.methods.size(); ++m) {
    SvgSeries v{result.methods[m], sides, {}, false, ""};
    SvgSeries b{result.methods[m], sides, {}, false, ""};
    SvgSeries d{result.methods[m], sides, {}, false, ""};
    for (const SideResult& side : result.sides) {
      const MethodStats& stats = side.methods[m];
      const bool has = stats.HasStats(result.trials);
      v.y.push_back(has ? stats.validation_error_m : nan);
      b.y.push_back(has ? stats.e_b_rmse : nan);
      d.y.push_back(has ? stats.e_d_rmse : nan);
    }
    validation.series.push_back(v);
    e_b.series.push_back(b);
    e_d.series.push_back(d);
  }
  SvgSeries crlb_b{"CRLB", sides, {}, true, "#000"};
  SvgSeries crlb_d{"CRLB", sides, {}, true, "#000"};
  for (const SideResult& side : result.sides) {
    crlb_b.y.push_back(side.crlb.e_b_std);
    crlb_d.y.push_back(side.crlb.e_d_std);
  }
  e_b.series.push_back(crlb_b);
  e_d.series.push_back(crlb_d);
  SvgSeries uncalibrated{
      "uncalibrated",
      sides,
      std::vector<double>(sides.size(), result.uncalibrated.MeanM()),
      true,
      "#888"};
  validation.series.push_back(uncalibrated);
  return internal::RenderSvgFigure(
      "odocal design-track: " + std::to_string(result.trials) +
          " trials per side",
      {validation, e_b, e_d});
}

}  // namespace odocal
