// The error contract of include/odocal/odocal.h, checked across the public
// API: every public function that takes a 'std::string* error' accepts a
// null one, refuses invalid input with false (not a crash, not an abort),
// and a method that cannot estimate from valid data says usable = false.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/odocal.h"

namespace odocal {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A small valid UMBmark dataset with known errors, simulated.
Dataset SmallSquare() {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.side_m = 1.0;
  options.runs_per_direction = 2;
  options.errors = {0.99, 1.01, 1.0};
  Dataset dataset;
  EXPECT_TRUE(SimulateUmbmark(options, &dataset, nullptr));
  return dataset;
}

TEST(ErrorContractTest, TypesRefuseNonPositiveAndNonFiniteRobots) {
  for (double bad : {0.0, -1.0, kNan, kInf}) {
    RobotParams robot = PaperRobot();
    robot.wheelbase_m = bad;
    EXPECT_FALSE(robot.IsValid(nullptr)) << bad;
    robot = PaperRobot();
    robot.counts_per_rev = bad;
    EXPECT_FALSE(robot.IsValid(nullptr)) << bad;
  }
  DiameterModel model;
  EXPECT_FALSE(ParseDiameterModel("middle", &model));
}

TEST(ErrorContractTest, FilesRefuseUnwritablePathsWithANullError) {
  EXPECT_FALSE(WriteFileAtomically("/nonexistent-dir/x.json", "{}", nullptr));
  EXPECT_FALSE(WriteFilesAtomically(
      {{"/nonexistent-dir/a", "a"}, {"/nonexistent-dir/b", "b"}}, nullptr));
}

TEST(ErrorContractTest, DatasetsRefuseMissingAndUnwritableDirectories) {
  Dataset dataset;
  EXPECT_FALSE(LoadDataset("/nonexistent-dir", &dataset, nullptr));
  EXPECT_FALSE(LoadDataset("", &dataset, nullptr));
  EXPECT_FALSE(WriteDataset(SmallSquare(), "/nonexistent-dir/sub", nullptr));
  // A trajectory run without a log cannot get commanded counts.
  Dataset trajectories;
  trajectories.type = ExperimentType::kTrajectories;
  trajectories.runs.resize(1);
  std::vector<EncoderSample> storage;
  EXPECT_EQ(RunCounts(trajectories, trajectories.runs[0], &storage, nullptr),
            nullptr);
}

TEST(ErrorContractTest, SimulationRefusesDegenerateOptions) {
  Dataset dataset;
  const auto refused = [&](SimulationOptions options) {
    return !options.IsValid(nullptr) &&
           !SimulateUmbmark(options, &dataset, nullptr);
  };
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.side_m = 0.0;
  EXPECT_TRUE(refused(options));
  options = SimulationOptions();
  options.nominal = PaperRobot();
  options.side_m = kNan;
  EXPECT_TRUE(refused(options));
  options = SimulationOptions();
  options.nominal = PaperRobot();
  options.runs_per_direction = 0;
  EXPECT_TRUE(refused(options));
  options = SimulationOptions();
  options.nominal = PaperRobot();
  options.dt_s = -0.1;
  EXPECT_TRUE(refused(options));
  options = SimulationOptions();
  options.nominal = PaperRobot();
  options.errors.e_b = 0.0;
  EXPECT_TRUE(refused(options));
  options = SimulationOptions();
  options.nominal = PaperRobot();
  options.nominal.wheelbase_m = kInf;
  EXPECT_TRUE(refused(options));
}

TEST(ErrorContractTest, ClosedFormsRefuseDatasetsWithoutBothDirections) {
  Dataset empty;
  ReturnErrors errors;
  EXPECT_FALSE(ComputeReturnErrors(empty, &errors, nullptr));
  EXPECT_FALSE(ComputeReturnErrors(empty, PaperRobot(), &errors, nullptr));
  ClosedFormEstimate estimate;
  // Return errors of zero runs: no mean to take.
  EXPECT_FALSE(EstimateClosedForm(ClosedFormMethod::kUmbmark,
                                  ReturnErrors(),
                                  1.0,
                                  PaperRobot(),
                                  &estimate,
                                  nullptr));
  ASSERT_TRUE(ComputeReturnErrors(SmallSquare(), &errors, nullptr));
  for (double side_m : {0.0, -1.0, kNan}) {
    EXPECT_FALSE(EstimateClosedForm(ClosedFormMethod::kCoupled,
                                    errors,
                                    side_m,
                                    PaperRobot(),
                                    &estimate,
                                    nullptr))
        << side_m;
  }
}

TEST(ErrorContractTest, RefinementRefusesDegenerateOptions) {
  const Dataset dataset = SmallSquare();
  RefinementResult result;
  const auto refused = [&](const RefinementOptions& options) {
    return !options.IsValid(nullptr) &&
           !RefineCalibration(
               dataset, options, ErrorParams(), &result, nullptr);
  };
  RefinementOptions options;
  options.max_iterations = 0;
  EXPECT_TRUE(refused(options));
  options = RefinementOptions();
  options.box.e_b_min = kNan;
  EXPECT_TRUE(refused(options));
  options = RefinementOptions();
  options.box.e_b_min = 1.3;  // Above e_b_max.
  EXPECT_TRUE(refused(options));
  options = RefinementOptions();
  options.loss_scale_m = kInf;
  EXPECT_TRUE(refused(options));
  LossType loss;
  EXPECT_FALSE(ParseLossType("l1", &loss));
  StartStrategy strategy;
  EXPECT_FALSE(ParseStartStrategy("random", &strategy));
}

TEST(ErrorContractTest, AMethodThatCannotEstimateIsNotUsableNotAnError) {
  // Only CW runs: valid data, but E_b and E_d cannot be separated.
  Dataset only_cw = SmallSquare();
  std::vector<DatasetRun> cw;
  for (const DatasetRun& run : only_cw.runs) {
    if (run.direction == Direction::kCw) cw.push_back(run);
  }
  only_cw.runs = cw;
  RefinementResult result;
  ASSERT_TRUE(RefineCalibration(
      only_cw, RefinementOptions(), ErrorParams(), &result, nullptr));
  EXPECT_FALSE(result.usable);
  EXPECT_FALSE(result.reason.empty());
  const MethodEstimate estimate = Estimate(
      Method::kRefined, PrepareMethodInputs(only_cw), RefinementOptions());
  EXPECT_FALSE(estimate.usable);
  EXPECT_FALSE(estimate.reason.empty());
}

TEST(ErrorContractTest, MethodListsAndCalibrationOptionsRefuseUnknownNames) {
  std::vector<std::string> methods;
  EXPECT_FALSE(ParseMethodList("umbmark,nonsense", &methods, nullptr));
  CalibrationOptions options;
  options.methods = {"nonsense"};
  EXPECT_FALSE(options.IsValid(nullptr));
  CalibrationResult result;
  EXPECT_FALSE(Calibrate(SmallSquare(), options, &result, nullptr));
  options = CalibrationOptions();
  options.methods = {"umbmark"};
  options.ros_method = "coupled";  // Not among the methods.
  EXPECT_FALSE(options.IsValid(nullptr));
  // A robot that was made invalid after loading.
  Dataset dataset = SmallSquare();
  dataset.robot.wheelbase_m = -1.0;
  EXPECT_FALSE(Calibrate(dataset, CalibrationOptions(), &result, nullptr));
  // Outputs: a method that is not in the result.
  ASSERT_TRUE(Calibrate(SmallSquare(), CalibrationOptions(), &result, nullptr));
  std::string yaml = "old";
  EXPECT_FALSE(RosParamsYaml(result, "nonsense", &yaml, nullptr, nullptr));
  EXPECT_EQ(yaml, "old");
}

TEST(ErrorContractTest, InvalidRefinementOptionsAreRefusedNotUnusable) {
  // Before any method runs: an option out of its range is invalid input
  // (false, naming the option), not a "refined" record that cannot
  // estimate from valid data.
  const Dataset dataset = SmallSquare();
  CalibrationOptions options;
  options.refinement.max_iterations = 0;
  std::string error;
  EXPECT_FALSE(options.IsValid(nullptr));
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error.rfind("max_iterations: ", 0), 0u) << error;
  CalibrationResult result;
  EXPECT_FALSE(Calibrate(dataset, options, &result, nullptr));
  EXPECT_TRUE(result.estimates.empty());
  options = CalibrationOptions();
  options.methods = {"umbmark"};  // Even where "refined" is not asked for.
  options.refinement.box.e_d_max = kNan;
  EXPECT_FALSE(Calibrate(dataset, options, &result, &error));
  EXPECT_EQ(error.rfind("e_d_max: ", 0), 0u) << error;
  // IsValid names the field apart from the message: a front-end option by
  // its table name, any other field by its path in the struct.
  std::string field;
  EXPECT_FALSE(options.refinement.IsValid(nullptr, &field));
  EXPECT_EQ(field, "e_d_max");
  RefinementOptions refinement;
  refinement.segmentation.max_turn_rad = 0.0;
  EXPECT_FALSE(refinement.IsValid(nullptr, &field));
  EXPECT_EQ(field, "segment_turn_rad");
  refinement = RefinementOptions();
  refinement.mount_box.max_yaw_rad = 4.0;  // Above pi.
  EXPECT_FALSE(refinement.IsValid(&error, &field));
  EXPECT_EQ(field, "mount_box.max_yaw_rad");
  EXPECT_EQ(error, "mount_box.max_yaw_rad: must be in (0, pi]");
  EXPECT_TRUE(RefinementOptions().IsValid(nullptr, &field));
  EXPECT_EQ(field, "");
}

TEST(ErrorContractTest, ClosedFormsOfDegenerateReturnErrorsAreNotUsable) {
  // UMBmark's x form, alpha = -(x_cw + x_ccw) / (4 L) (CONVENTIONS §5): on
  // a 2 m square x_cw = x_ccw = -7 m give alpha = 14 / 8 = 1.75 rad, past
  // pi/2, where E_b = (pi/2) / (pi/2 - alpha) is undefined. Valid data
  // that admit no estimate: true, usable = false, the reason.
  ReturnErrors errors;
  errors.num_cw = errors.num_ccw = 1;
  errors.x_cw_m = errors.x_ccw_m = -7.0;
  ClosedFormEstimate estimate;
  ASSERT_TRUE(EstimateClosedForm(ClosedFormMethod::kUmbmark,
                                 errors,
                                 2.0,
                                 PaperRobot(),
                                 &estimate,
                                 nullptr));
  EXPECT_FALSE(estimate.usable);
  EXPECT_NE(estimate.reason.find("pi/2"), std::string::npos) << estimate.reason;
  EXPECT_EQ(estimate.e_b, 1.0);  // No NaN, no inf leaks out.
  EXPECT_EQ(estimate.corrected.wheelbase_m, PaperRobot().wheelbase_m);
  // The same through Calibrate: every run's measured end 3.5 m behind its
  // start on a 1 m square gives alpha ~ 7 / 4 > pi/2 (the simulated
  // odometry ends are centimetres from the start).
  Dataset dataset = SmallSquare();
  for (DatasetRun& run : dataset.runs) run.end.x_m = -3.5;
  CalibrationOptions options;
  options.methods = {"umbmark", "coupled"};
  CalibrationResult result;
  ASSERT_TRUE(Calibrate(dataset, options, &result, nullptr));
  ASSERT_EQ(result.estimates.size(), 2u);
  for (const MethodEstimate& method : result.estimates) {
    EXPECT_FALSE(method.usable) << method.method;
    EXPECT_NE(method.reason.find("pi/2"), std::string::npos) << method.reason;
  }
  EXPECT_FALSE(result.IsUsable(nullptr));
}

// A null output is a programmer error (odocal.h, rule 5): CHECK, not false.
TEST(ErrorContractDeathTest, NullOutputsStopTheProgram) {
  const Dataset dataset = SmallSquare();
  CalibrationResult result;
  ASSERT_TRUE(Calibrate(dataset, CalibrationOptions(), &result, nullptr));
  ReturnErrors errors;
  ASSERT_TRUE(ComputeReturnErrors(dataset, &errors, nullptr));
  EXPECT_DEATH(Calibrate(dataset, CalibrationOptions(), nullptr, nullptr),
               "Calibrate: null result");
  EXPECT_DEATH(ComputeReturnErrors(dataset, nullptr, nullptr),
               "ComputeReturnErrors: null output");
  EXPECT_DEATH(EstimateClosedForm(ClosedFormMethod::kUmbmark,
                                  errors,
                                  dataset.side_m,
                                  dataset.robot,
                                  nullptr,
                                  nullptr),
               "EstimateClosedForm: null output");
  EXPECT_DEATH(
      RefineCalibration(
          dataset, RefinementOptions(), ErrorParams(), nullptr, nullptr),
      "RefineCalibration: null result");
  EXPECT_DEATH(RosParamsYaml(result, "umbmark", nullptr, nullptr, nullptr),
               "RosParamsYaml: null yaml");
  EXPECT_DEATH(RenderCalibrationReportSvg(dataset, result, nullptr, nullptr),
               "RenderCalibrationReportSvg: null svg");
  EXPECT_DEATH(ReadResultEstimate("none.json", "", nullptr, nullptr),
               "ReadResultEstimate: null estimate");
  EXPECT_DEATH(ReadResumableLines("none.jsonl", {}, "", nullptr, nullptr),
               "ReadResumableLines: null kept");
}

// The readers of odocal's own outputs refuse what is not one, with a null
// error too.
TEST(ErrorContractTest, OutputReadersRefuseMissingFilesWithANullError) {
  ResultEstimate estimate;
  EXPECT_FALSE(
      ReadResultEstimate("/nonexistent/result.json", "", &estimate, nullptr));
  EXPECT_FALSE(ReadResultEstimate("/dev/null", "", &estimate, nullptr));
  std::vector<std::string> kept;
  // A missing previous output is no error: nothing is kept.
  EXPECT_TRUE(
      ReadResumableLines("/nonexistent/out.jsonl", {"a"}, "", &kept, nullptr));
  EXPECT_TRUE(kept.empty());
  // An empty dataset summarises to nothing.
  EXPECT_TRUE(SummariseDataset(Dataset()).runs.empty());
}

TEST(ErrorContractTest, ReportAcceptsANullError) {
  CalibrationResult result;
  const Dataset dataset = SmallSquare();
  ASSERT_TRUE(Calibrate(dataset, CalibrationOptions(), &result, nullptr));
  std::string svg;
  EXPECT_TRUE(RenderCalibrationReportSvg(dataset, result, &svg, nullptr));
  ReportOptions options;
  options.method = "nonsense";
  EXPECT_FALSE(
      RenderCalibrationReportSvg(dataset, result, options, &svg, nullptr));
}

TEST(ErrorContractTest, TrackDesignRefusesDegenerateOptions) {
  NoiseModel noise;
  EXPECT_FALSE(ParseNoiseModel("linear:-1", &noise, nullptr));
  EXPECT_FALSE(ParseNoiseModel("table:/nonexistent.csv", &noise, nullptr));
  EXPECT_FALSE(ParseNoiseModel("gaussian", &noise, nullptr));
  DesignResult result;
  const auto refused = [&](const DesignOptions& options) {
    return !options.IsValid(nullptr) && !DesignTrack(options, &result, nullptr);
  };
  DesignOptions options;
  options.robot = PaperRobot();
  options.trials = 0;
  EXPECT_TRUE(refused(options));
  options = DesignOptions();
  options.robot = PaperRobot();
  options.sides_m = {};
  EXPECT_TRUE(refused(options));
  options = DesignOptions();
  options.robot = PaperRobot();
  options.sides_m = {1.0, 1.0};
  EXPECT_TRUE(refused(options));
  options = DesignOptions();
  options.robot = PaperRobot();
  options.sides_m = {-1.0};
  EXPECT_TRUE(refused(options));
  options = DesignOptions();
  options.robot = PaperRobot();
  options.methods = {"nonsense"};
  EXPECT_TRUE(refused(options));
  options = DesignOptions();
  options.robot = PaperRobot();
  options.jobs = 0;
  EXPECT_TRUE(refused(options));
  CramerRaoBound bound;
  EXPECT_FALSE(ComputeCramerRaoBound(PaperRobot(),
                                     ErrorParams(),
                                     DiameterModel::kAvg,
                                     /*side_m=*/-1.0,
                                     5,
                                     0.2,
                                     0.1,
                                     0.01,
                                     &bound,
                                     nullptr));
}

TEST(ErrorContractTest, RosImportRefusesMissingFilesAndInvalidConfigs) {
  ImportConfig config;
  EXPECT_FALSE(LoadImportConfig("/nonexistent/import.yaml", &config, nullptr));
  EXPECT_FALSE(config.IsValid(nullptr));  // No side, no topic.
  Dataset dataset;
  EXPECT_FALSE(
      ImportBag("/nonexistent.mcap", config, &dataset, nullptr, nullptr));
  BagInfo info;
  EXPECT_FALSE(DescribeBag("/nonexistent.mcap", &info, nullptr));
  EXPECT_FALSE(IsBagPath("/nonexistent.mcap"));
}

}  // namespace
}  // namespace odocal
