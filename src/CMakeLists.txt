# The odocal library. Sources are listed explicitly, grouped by area; each
# area appends to its own block.
add_library(odocal
  # Core: types, kinematics, odometry, simulation.
  odocal/types.cc
  odocal/odometry.cc
  odocal/simulation.cc
  odocal/internal/atomic_file.cc
  # Datasets: loading, validation, writing.
  odocal/dataset_writer.cc
  odocal/dataset_loader.cc
  odocal/optiodom_reader.cc
  odocal/internal/csv.cc
  # Closed forms and calibration.
  odocal/closed_form.cc
  odocal/calibration.cc
  # Refinement.
  odocal/refinement.cc
  # Fleet: the SVG report.
  odocal/report.cc
  # Track design.
  odocal/track_design.cc
  odocal/internal/svg_plot.cc
)
add_library(odocal::odocal ALIAS odocal)
target_compile_features(odocal PUBLIC cxx_std_17)
target_include_directories(odocal
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE
    ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(odocal
  PUBLIC Eigen3::Eigen Ceres::ceres
  PRIVATE glog::glog yaml-cpp nlohmann_json::nlohmann_json)
odocal_set_warnings(odocal)
