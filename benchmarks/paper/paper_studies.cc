// The seed paper's simulation studies, one command each (docs/results.md):
//
//   paper_studies fig3|fig4|fig5|table2|efficiency|all
//                 [--out=DIR] [--trials=N] [--jobs=N] [--seed=N]
//
// Each study writes DIR/<study>.svg (and DIR/<study>.json with the raw
// numbers) and prints a Markdown summary to stdout. Studies, not tests: they
// are not part of ctest.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "odocal/closed_form.h"
#include "odocal/dataset.h"
#include "odocal/files.h"
#include "odocal/simulation.h"
#include "odocal/track_design.h"
#include "odocal/util/svg_plot.h"

namespace odocal {
namespace {

using internal::SvgPanel;
using internal::SvgSeries;

struct StudyFlags {
  std::string out_dir = ".";
  int trials = 1000;
  int jobs = 2;
  uint64_t seed = 1;
};

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

bool Write(const StudyFlags& flags,
           const std::string& name,
           const std::string& content) {
  std::string error;
  if (!WriteFileAtomically(flags.out_dir + "/" + name, content, &error)) {
    std::cerr << error << "\n";
    return false;
  }
  return true;
}

bool RunDesign(const DesignOptions& options, DesignResult* result) {
  std::string error;
  if (!DesignTrack(options, result, &error)) {
    std::cerr << "design-track: " << error << "\n";
    return false;
  }
  return true;
}

std::vector<double> Sides(const DesignResult& result) {
  std::vector<double> sides;
  for (const SideResult& side : result.sides) sides.push_back(side.side_m);
  return sides;
}

// One series per method of 'value(stats, side)'.
std::vector<SvgSeries> MethodSeries(
    const DesignResult& result,
    const std::function<double(const MethodStats&, const SideResult&)>& value) {
  std::vector<SvgSeries> series;
  for (size_t m = 0; m < result.methods.size(); ++m) {
    SvgSeries s{result.methods[m], Sides(result), {}, false, ""};
    for (const SideResult& side : result.sides) {
      const MethodStats& stats = side.methods[m];
      s.y.push_back(stats.HasStats(result.trials) ? value(stats, side) : NAN);
    }
    series.push_back(s);
  }
  return series;
}

// Fig. 3: E_b, E_d error after calibration, noise-free, L = 0.2, 1, 4, 16 m,
// from E_b = E_d = 0.99, under the avg and the right diameter models.
bool Fig3(const StudyFlags& flags) {
  std::vector<SvgPanel> panels;
  std::string json = "{";
  std::cout << "## Fig. 3: |E_b|, |E_d| error after calibration "
               "(E_b = E_d = 0.99, noise-free)\n";
  for (DiameterModel model : {DiameterModel::kAvg, DiameterModel::kRight}) {
    DesignOptions options;
    options.robot = PaperRobot();
    options.sides_m = {0.2, 1.0, 4.0, 16.0};
    options.errors = {0.99, 0.99, 1.0};
    options.diameter_model = model;
    ParseNoiseModel("linear:0", &options.noise, nullptr);
    options.trials = 1;
    options.jobs = flags.jobs;
    DesignResult result;
    if (!RunDesign(options, &result)) return false;
    const std::string name = DiameterModelName(model);
    panels.push_back(
        {"E_b error, " + name + " model",
         "square side L (m)",
         "|E_b estimate - E_b|",
         true,
         true,
         MethodSeries(result, [](const MethodStats& s, const SideResult&) {
           return std::abs(s.e_b_bias);
         })});
    panels.push_back(
        {"E_d error, " + name + " model",
         "square side L (m)",
         "|E_d estimate - E_d|",
         true,
         true,
         MethodSeries(result, [](const MethodStats& s, const SideResult&) {
           return std::abs(s.e_d_bias);
         })});
    json += std::string(json.size() > 1 ? "," : "") + "\"" + name +
            "\":" + DesignResultToJson(result, options);
    std::cout << "\n"
              << name << " model, |E_b error| / |E_d error|:\n\n| method |";
    for (double side : Sides(result)) std::cout << " L = " << side << " m |";
    std::cout << "\n|---|";
    for (size_t i = 0; i < result.sides.size(); ++i) std::cout << "---|";
    std::cout << "\n";
    for (size_t m = 0; m < result.methods.size(); ++m) {
      std::cout << "| " << result.methods[m] << " |";
      for (const SideResult& side : result.sides) {
        std::cout << " " << Format("%.1e", std::abs(side.methods[m].e_b_bias))
                  << " / " << Format("%.1e", std::abs(side.methods[m].e_d_bias))
                  << " |";
      }
      std::cout << "\n";
    }
  }
  json += "}\n";
  return Write(flags, "fig3.json", json) &&
         Write(flags,
               "fig3.svg",
               internal::RenderSvgFigure(
                   "Fig. 3: parameter error after calibration, E_b = E_d = "
                   "0.99, no noise",
                   panels,
                   2));
}

// Fig. 4: the systematic final position errors (E_b = 0.97, E_d = 0.98,
// noise-free) against the Table-1 std, L = 1..4 m.
bool Fig4(const StudyFlags& flags) {
  const NoiseModel paper = PaperNoiseModel();
  std::vector<double> sides = {1.0, 2.0, 3.0, 4.0};
  SvgSeries cw{"systematic CW", sides, {}, false, ""};
  SvgSeries ccw{"systematic CCW", sides, {}, false, ""};
  SvgSeries noise{"Table-1 std", sides, {}, true, "#000"};
  SvgSeries rel_cw{"std / CW", sides, {}, false, ""};
  SvgSeries rel_ccw{"std / CCW", sides, {}, false, ""};
  std::cout << "## Fig. 4: final position error (E_b = 0.97, E_d = 0.98) vs "
               "Table-1 std\n\n| L (m) | CW error (m) | CCW error (m) | "
               "std (m) | std/CW | std/CCW |\n|---|---|---|---|---|---|\n";
  std::string json = "{\"sides\":[";
  for (double side_m : sides) {
    SimulationOptions sim;
    sim.nominal = PaperRobot();
    sim.errors = {0.97, 0.98, 1.0};
    sim.side_m = side_m;
    sim.runs_per_direction = 1;
    Dataset dataset;
    ReturnErrors errors;
    std::string error;
    if (!SimulateUmbmark(sim, &dataset, &error) ||
        !ComputeReturnErrors(dataset, &errors, &error)) {
      std::cerr << error << "\n";
      return false;
    }
    const double r_cw = std::hypot(errors.x_cw_m, errors.y_cw_m);
    const double r_ccw = std::hypot(errors.x_ccw_m, errors.y_ccw_m);
    const double std_m = paper.EndpointStdM(side_m);
    cw.y.push_back(r_cw);
    ccw.y.push_back(r_ccw);
    noise.y.push_back(std_m);
    rel_cw.y.push_back(std_m / r_cw);
    rel_ccw.y.push_back(std_m / r_ccw);
    std::cout << "| " << side_m << " | " << Format("%.3f", r_cw) << " | "
              << Format("%.3f", r_ccw) << " | " << Format("%.3f", std_m)
              << " | " << Format("%.3f", std_m / r_cw) << " | "
              << Format("%.3f", std_m / r_ccw) << " |\n";
    json += std::string(side_m > 1.0 ? "," : "") +
            "{\"side_m\":" + FormatDouble(side_m) +
            ",\"cw_m\":" + FormatDouble(r_cw) +
            ",\"ccw_m\":" + FormatDouble(r_ccw) +
            ",\"std_m\":" + FormatDouble(std_m) + "}";
  }
  json += "]}\n";
  const std::vector<SvgPanel> panels = {
      {"(a) systematic error and Table-1 std",
       "square side L (m)",
       "final position error (m)",
       false,
       false,
       {cw, ccw, noise}},
      {"(b) relative size of the non-systematic error",
       "square side L (m)",
       "Table-1 std / systematic error",
       false,
       true,
       {rel_cw, rel_ccw}}};
  return Write(flags, "fig4.json", json) &&
         Write(flags,
               "fig4.svg",
               internal::RenderSvgFigure(
                   "Fig. 4: final position errors, E_b = 0.97, E_d = 0.98",
                   panels));
}

// Fig. 5: E_b = 0.96, E_d = 0.98, calibrate on 1-4 m with Table-1 noise,
// validate on the 4 m square, CW and CCW.
bool Fig5(const StudyFlags& flags) {
  DesignOptions options;
  options.robot = PaperRobot();
  options.sides_m = {1.0, 2.0, 3.0, 4.0};
  options.errors = {0.96, 0.98, 1.0};
  options.trials = flags.trials;
  options.seed = flags.seed;
  options.jobs = flags.jobs;
  DesignResult result;
  if (!RunDesign(options, &result)) return false;
  const double cw0 = result.uncalibrated.cw_m;
  const double ccw0 = result.uncalibrated.ccw_m;
  const std::vector<SvgPanel> panels = {
      {"CW, relative to uncalibrated (" + Format("%.2f", cw0) + " m)",
       "calibration square side L (m)",
       "validation error / uncalibrated",
       false,
       true,
       MethodSeries(result,
                    [cw0](const MethodStats& s, const SideResult&) {
                      return s.validation_error_cw_m / cw0;
                    })},
      {"CCW, relative to uncalibrated (" + Format("%.2f", ccw0) + " m)",
       "calibration square side L (m)",
       "validation error / uncalibrated",
       false,
       true,
       MethodSeries(result, [ccw0](const MethodStats& s, const SideResult&) {
         return s.validation_error_ccw_m / ccw0;
       })}};
  std::cout << "## Fig. 5: 4 m validation error after calibration on L "
               "(E_b = 0.96, E_d = 0.98, Table-1 noise, "
            << result.trials << " trials)\n\nUncalibrated: CW "
            << Format("%.3f", cw0) << " m, CCW " << Format("%.3f", ccw0)
            << " m. Mean validation error CW / CCW in m:\n\n| method |";
  for (double side : Sides(result)) std::cout << " L = " << side << " m |";
  std::cout << " best L |\n|---|---|---|---|---|---|\n";
  for (size_t m = 0; m < result.methods.size(); ++m) {
    std::cout << "| " << result.methods[m] << " |";
    for (const SideResult& side : result.sides) {
      std::cout << " " << Format("%.3f", side.methods[m].validation_error_cw_m)
                << " / "
                << Format("%.3f", side.methods[m].validation_error_ccw_m)
                << " |";
    }
    for (const auto& [method, side_m] : result.recommended) {
      if (method == result.methods[m]) std::cout << " " << side_m << " m |";
    }
    std::cout << "\n";
  }
  return Write(
             flags, "fig5.json", DesignResultToJson(result, options) + "\n") &&
         Write(flags,
               "fig5.svg",
               internal::RenderSvgFigure(
                   "Fig. 5: 4 m validation error after calibration on L x L, "
                   "E_b = 0.96, E_d = 0.98, Table-1 noise",
                   panels));
}

double UncalibratedCwError(double e_b, double e_d) {
  const RobotParams nominal = PaperRobot();
  ValidationError validation;
  std::string error;
  if (!ComputeValidationError(nominal,
                              {e_b, e_d, 1.0},
                              DiameterModel::kAvg,
                              nominal,
                              4.0,
                              0.2,
                              0.1,
                              &validation,
                              &error)) {
    // The rays of Table2 keep E_b and E_d above 0.8: a bug if reached.
    std::cerr << "table2: " << error << "\n";
    std::exit(EXIT_FAILURE);
  }
  return validation.cw_m;
}

// The scale k along (E_b, E_d) = (1 - k db, 1 - k dd) at which the
// uncalibrated 4 m CW error is 'target_m' (bisection; the error grows
// monotonically with k on [0, k_max], checked).
bool SolveRay(double db, double dd, double target_m, double* k) {
  double lo = 0.0;
  double hi = 4.0;
  if (UncalibratedCwError(1 - hi * db, 1 - hi * dd) < target_m) return false;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (UncalibratedCwError(1 - mid * db, 1 - mid * dd) < target_m ? lo : hi) =
        mid;
  }
  *k = 0.5 * (lo + hi);
  return true;
}

// Table 2: a pair with a 134.5 cm uncalibrated 4 m CW error; UMBmark on 4 m
// and the coupled form on 2 m (Table-1 noise), validated on 4 m CW.
bool Table2(const StudyFlags& flags) {
  constexpr double kTargetCwError_m = 1.345;
  struct Ray {
    const char* name;
    double db, dd;
  };
  const Ray rays[] = {
      {"E_b, E_d errors in the Fig. 5 proportion 2:1", 0.04, 0.02},
      {"wheelbase error only (E_d = 1)", 0.04, 0.0},
      {"E_d < 1, E_b > 1 (proportion -2:1)", -0.04, 0.02}};
  std::string json = "[";
  std::cout << "## Table 2: pairs with a 134.5 cm uncalibrated 4 m CW error "
               "(Table-1 noise, "
            << flags.trials
            << " trials)\n\nMean CW error on the noise-free 4 m validation "
               "square after calibration (cm):\n\n| pair | E_b | E_d | "
               "UMBmark 4 m | coupled 2 m | coupled 4 m | UMBmark 2 m | "
               "refined 4 m |\n|---|---|---|---|---|---|---|---|\n";
  for (const Ray& ray : rays) {
    double k = 0.0;
    if (!SolveRay(ray.db, ray.dd, kTargetCwError_m, &k)) {
      std::cerr << "table2: no pair on the ray " << ray.name << "\n";
      return false;
    }
    DesignOptions options;
    options.robot = PaperRobot();
    options.sides_m = {2.0, 4.0};
    options.errors = {1 - k * ray.db, 1 - k * ray.dd, 1.0};
    options.trials = flags.trials;
    options.seed = flags.seed;
    options.jobs = flags.jobs;
    options.methods = {"umbmark", "coupled", "refined"};
    DesignResult result;
    if (!RunDesign(options, &result)) return false;
    const auto cw_cm = [&](int side, int method) {
      return Format(
          "%.1f",
          100 * result.sides[side].methods[method].validation_error_cw_m);
    };
    std::cout << "| " << ray.name << " | " << Format("%.4f", options.errors.e_b)
              << " | " << Format("%.4f", options.errors.e_d) << " | "
              << cw_cm(1, 0) << " | " << cw_cm(0, 1) << " | " << cw_cm(1, 1)
              << " | " << cw_cm(0, 0) << " | " << cw_cm(1, 2) << " |\n";
    json += std::string(json.size() > 1 ? "," : "") +
            DesignResultToJson(result, options);
  }
  std::cout << "| paper (experiment) | | | 32.4 | 12.8 | | | |\n";
  json += "]\n";
  return Write(flags, "table2.json", json);
}

// Estimator efficiency: RMSE / CRLB against L (Table-1 noise, proportional
// to L outside 1-4 m; E_b = 0.96, E_d = 0.98).
bool Efficiency(const StudyFlags& flags) {
  DesignOptions options;
  options.robot = PaperRobot();
  options.sides_m = {0.2, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0};
  options.errors = {0.96, 0.98, 1.0};
  options.trials = flags.trials;
  options.seed = flags.seed;
  options.jobs = flags.jobs;
  DesignResult result;
  if (!RunDesign(options, &result)) return false;
  const std::vector<SvgPanel> panels = {
      {"E_b: RMSE / CRLB",
       "square side L (m)",
       "RMSE / Cramer-Rao bound",
       true,
       true,
       MethodSeries(result,
                    [](const MethodStats& s, const SideResult& side) {
                      return s.e_b_rmse / side.crlb.e_b_std;
                    })},
      {"E_d: RMSE / CRLB",
       "square side L (m)",
       "RMSE / Cramer-Rao bound",
       true,
       true,
       MethodSeries(result, [](const MethodStats& s, const SideResult& side) {
         return s.e_d_rmse / side.crlb.e_d_std;
       })}};
  std::cout << "## Estimator efficiency: RMSE / CRLB (E_b = 0.96, E_d = 0.98, "
               "Table-1 noise, "
            << result.trials << " trials)\n\n| L (m) | CRLB E_b | CRLB E_d |";
  for (const std::string& method : result.methods) {
    std::cout << " " << method << " |";
  }
  std::cout << "\n|---|---|---|";
  for (size_t m = 0; m < result.methods.size(); ++m) std::cout << "---|";
  std::cout << "\n";
  for (const SideResult& side : result.sides) {
    std::cout << "| " << side.side_m << " | "
              << Format("%.2e", side.crlb.e_b_std) << " | "
              << Format("%.2e", side.crlb.e_d_std) << " |";
    for (const MethodStats& stats : side.methods) {
      std::cout << " " << Format("%.2f", stats.e_b_rmse / side.crlb.e_b_std)
                << " / " << Format("%.2f", stats.e_d_rmse / side.crlb.e_d_std)
                << (stats.failures > 0
                        ? " (" + std::to_string(stats.failures) + " failed)"
                        : std::string())
                << " |";
    }
    std::cout << "\n";
  }
  return Write(flags,
               "efficiency.json",
               DesignResultToJson(result, options) + "\n") &&
         Write(flags,
               "efficiency.svg",
               internal::RenderSvgFigure(
                   "Estimator efficiency: RMSE / CRLB, E_b = 0.96, E_d = 0.98, "
                   "Table-1 noise",
                   panels));
}

int Main(int argc, char** argv) {
  const std::map<std::string, std::function<bool(const StudyFlags&)>> studies =
      {{"fig3", Fig3},
       {"fig4", Fig4},
       {"fig5", Fig5},
       {"table2", Table2},
       {"efficiency", Efficiency}};
  const char kUsage[] =
      "usage: paper_studies fig3|fig4|fig5|table2|efficiency|all "
      "[--out=DIR] [--trials=N] [--jobs=N] [--seed=N]\n";
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  StudyFlags flags;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&arg](const char* prefix) -> const char* {
      return arg.rfind(prefix, 0) == 0 ? arg.c_str() + std::strlen(prefix)
                                       : nullptr;
    };
    if (const char* v = value("--out=")) {
      flags.out_dir = v;
    } else if (const char* v = value("--trials=")) {
      flags.trials = std::atoi(v);
    } else if (const char* v = value("--jobs=")) {
      flags.jobs = std::atoi(v);
    } else if (const char* v = value("--seed=")) {
      flags.seed = std::strtoull(v, nullptr, 10);
    } else {
      std::cerr << "paper_studies: unknown argument " << arg << "\n" << kUsage;
      return 2;
    }
  }
  if (flags.trials < 1 || flags.jobs < 1) {
    std::cerr << "paper_studies: --trials and --jobs must be >= 1\n";
    return 2;
  }
  const std::string study = argv[1];
  if (study == "all") {
    for (const auto& [name, run] : studies) {
      if (!run(flags)) return 1;
      std::cout << "\n";
    }
    return 0;
  }
  const auto it = studies.find(study);
  if (it == studies.end()) {
    std::cerr << "paper_studies: unknown study " << study << "\n" << kUsage;
    return 2;
  }
  return it->second(flags) ? 0 : 1;
}

}  // namespace
}  // namespace odocal

int main(int argc, char** argv) { return odocal::Main(argc, argv); }
