add_executable(odometry_benchmark odometry_benchmark.cc)
target_include_directories(odometry_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(odometry_benchmark PRIVATE odocal benchmark::benchmark)
odocal_set_warnings(odometry_benchmark)

# Refinement.
add_executable(refinement_benchmark refinement_benchmark.cc)
# BM_PassOverOneRun times the internal passes.
target_include_directories(refinement_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(refinement_benchmark PRIVATE odocal glog::glog benchmark::benchmark)
odocal_set_warnings(refinement_benchmark)

# Track design.
add_executable(track_design_benchmark track_design_benchmark.cc)
target_link_libraries(track_design_benchmark PRIVATE odocal glog::glog benchmark::benchmark)
odocal_set_warnings(track_design_benchmark)
add_subdirectory(paper)
add_executable(refinement_study refinement_study.cc)
target_link_libraries(refinement_study PRIVATE odocal glog::glog)
odocal_set_warnings(refinement_study)

# Loading (LoadDataset of long logs: speed and peak memory).
add_executable(loading_benchmark loading_benchmark.cc)
target_link_libraries(loading_benchmark PRIVATE odocal glog::glog benchmark::benchmark)
odocal_set_warnings(loading_benchmark)
