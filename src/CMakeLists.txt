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
# The lanes of the refinement's passes (refine/passes/lanes.h): GCC's vector
# extensions where the compiler is g++, portable C++ elsewhere (clang++
# builds the sanitizer tree, scripts/build) or with this option. Defined for
# every target that includes the library's internal headers (tests,
# benchmarks), so that all see one definition.
option(ODOCAL_PORTABLE_LANES "The passes' lanes in portable C++ also with g++" OFF)
if(ODOCAL_PORTABLE_LANES)
  target_compile_definitions(odocal PUBLIC $<BUILD_INTERFACE:ODOCAL_PORTABLE_LANES>)
endif()
# A precompiled Ceres header (ceres/ceres.h, with Eigen) for the parts whose
# sources include Ceres, directly or through core/diff_drive_kinematics.h
# (docs/performance.md, "Build time"). On by default only without a compiler
# launcher: ccache declines sources compiled with a precompiled header (unless
# told sloppiness=pch_defines,time_macros), and a warm cache saves far more.
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(odocal_pch_default OFF)
else()
  set(odocal_pch_default ON)
endif()
option(ODOCAL_PCH "Precompile ceres/ceres.h for the Ceres-heavy parts" ${odocal_pch_default})
if(ODOCAL_PCH)
  target_precompile_headers(odocal PRIVATE <ceres/ceres.h>)
  get_target_property(odocal_sources odocal SOURCES)
  foreach(source IN LISTS odocal_sources)
    if(NOT source MATCHES "/odocal/(refine|design|methods|closed|sim)/")
      set_source_files_properties(${source} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
    endif()
  endforeach()
endif()
# Position-independent outside the sanitizer build, whether or not the Python
# module (a shared object) is built: a build/ configured first by scripts/demo
# (no Python packages) and then by scripts/test (Python on) keeps its objects.
if(NOT ODOCAL_SANITIZE)
  set_target_properties(odocal PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
