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
//   std::string ros = odocal::RosParamsYaml(result, result.ros_method, &warn);
//   odocal::RenderCalibrationReportSvg(dataset, result, &svg, &error);
//
// Every function reports expected failures by returning false and filling a
// std::string* error; no exception crosses the API. See docs/fleet.md.
//
// Units & frames: SI units everywhere (m, rad, s). Poses are in a run's
// frame: the robot's pose at the start of the run, x forward, y left, yaw
// counter-clockwise positive (REP-103). Encoder counts are cumulative and
// count up when the wheel drives the robot forward. E_b = b_actual / b_n,
// E_d = D_R / D_L, E_s = D_a,actual / D_a,n (types.h). The header of each
// part states its own units and frames.
#ifndef ODOCAL_ODOCAL_H_
#define ODOCAL_ODOCAL_H_

#include "odocal/calibration.h"   // Calibrate, ResultToJson, RosParamsYaml.
#include "odocal/closed_form.h"   // UMBmark and coupled closed forms.
#include "odocal/dataset.h"       // Dataset, LoadDataset, WriteDataset.
#include "odocal/odometry.h"      // Dead reckoning from encoder counts.
#include "odocal/refinement.h"    // Ceres refinement of E_b, E_d (, E_s).
#include "odocal/report.h"        // The SVG calibration report.
#include "odocal/simulation.h"    // Simulated UMBmark runs.
#include "odocal/track_design.h"  // Test-track design (Monte Carlo, CRLB).
#include "odocal/types.h"         // RobotParams, ErrorParams, Pose2, ...

#endif  // ODOCAL_ODOCAL_H_
