# The odocal library, one folder per part (docs/architecture.md). Each part's
# CMakeLists.txt adds its sources to the one `odocal` target; the allowed
# include directions between parts are checked by tests/architecture/.
add_library(odocal)
add_library(odocal::odocal ALIAS odocal)
foreach(part util bag core io sim closed refine methods design fleet ros)
  add_subdirectory(odocal/${part})
endforeach()
target_compile_features(odocal PUBLIC cxx_std_17)
# odocal/version.h, from the project version.
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.h.in
               ${PROJECT_BINARY_DIR}/include/odocal/version.h @ONLY)
target_include_directories(odocal
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE
    ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(odocal
  PUBLIC Eigen3::Eigen Ceres::ceres
  PRIVATE glog::glog yaml-cpp nlohmann_json::nlohmann_json)
odocal_set_warnings(odocal)
