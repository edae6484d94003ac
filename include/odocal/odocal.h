// odocal: calibration of the systematic odometry errors of differential-drive
// robots. The umbrella header of the library API for fleet tooling; include
// it, link odocal::odocal (find_package(odocal REQUIRED)). The flow:
//
//   odocal::Dataset dataset;                      // dataset.h
//   odocal::LoadDataset(dir, &dataset, &error);   // dataset.yaml or OptiOdom
//   odocal::CalibrationOptions options;           // calibration.h
//   odocal::CalibrationResult result;
//   odocal::Calibrate(dataset, options, &result, &error);
//   std::string json = odocal::ResultToJson(result);  // CONTRACT result JSON
//   odocal::RosParamsYaml(result, result.ros_method, &ros, &warn, &error);
//   odocal::RenderCalibrationReportSvg(dataset, result, &svg, &error);
//
// The error contract, the same for every public function of odocal:
//  1. No exception crosses the API, and no input a user controls (a file, a
//     dataset, an option, a number) makes odocal crash or abort.
//  2. Invalid input (an unreadable or malformed file, an option out of its
//     range, a non-positive radius) returns false and fills 'error' with one
//     line naming what is wrong (the file and line, the key, the option).
//  3. Valid input from which a method cannot estimate (only CW runs,
//     trajectories without turning, a singular problem) is not an error: the
//     call returns true and the estimate says usable = false and why
//     ('reason'), so that the other methods' answers are kept.
//  4. Every 'std::string* error' (and 'warning') may be null.
//  5. glog CHECK is for programmer errors only: a broken precondition that no
//     input can cause, such as a null output pointer.
// tests/architecture/error_contract_test.cc calls every public function with
// a null 'error' and with degenerate input. See docs/architecture.md.
//
// Units & frames: SI units everywhere (m, rad, s). Poses are in a run's
// frame: the robot's pose at the start of the run, x forward, y left, yaw
// counter-clockwise positive (REP-103). Encoder counts are cumulative and
// count up when the wheel drives the robot forward. E_b = b_actual / b_n,
// E_d = D_R / D_L, E_s = D_a,actual / D_a,n (types.h). The header of each
// part states its own units and frames.
#ifndef ODOCAL_ODOCAL_H_
#define ODOCAL_ODOCAL_H_

#include "odocal/batch.h"        // CalibrateMany: many datasets, in order.
#include "odocal/calibration.h"  // Calibrate, ResultToJson, RosParamsYaml.
#include "odocal/closed_form.h"  // UMBmark and coupled closed forms.
#include "odocal/dataset.h"      // Dataset, LoadDataset, WriteDataset.
#include "odocal/files.h"        // Atomic file writing, FormatDouble.
#include "odocal/input.h"        // LoadInput: a dataset or a bag, detected.
#include "odocal/methods.h"      // The methods and Estimate().
#include "odocal/odometry.h"     // Dead reckoning from encoder counts.
#include "odocal/refinement.h"   // Ceres refinement of E_b, E_d (, E_s).
#include "odocal/refinement_options.h"  // Its options by name, as text.
#include "odocal/report.h"              // The SVG calibration report.
#include "odocal/ros_import.h"          // ROS bags into a Dataset.
#include "odocal/simulation.h"          // Simulated UMBmark runs.
#include "odocal/track_design.h"  // Test-track design (Monte Carlo, CRLB).
#include "odocal/types.h"         // RobotParams, ErrorParams, Pose2, ...
#include "odocal/validation.h"    // Held-out final position errors.
#include "odocal/version.h"       // kVersion.

#endif  // ODOCAL_ODOCAL_H_
