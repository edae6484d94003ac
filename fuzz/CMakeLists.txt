# libFuzzer targets, built with clang++ (-fsanitize=fuzzer,address,undefined).
# A separate project because the main build uses g++: the top-level
# tests/CMakeLists.txt builds it as an ExternalProject when clang++ is found
# and registers fuzz.* ctest tests. The library sources under test are
# compiled in here (with coverage instrumentation) rather than linked from the
# g++-built libodocal, which would give the fuzzer no coverage feedback.
cmake_minimum_required(VERSION 3.16)
project(odocal_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(glog REQUIRED)
find_package(yaml-cpp REQUIRED)

set(ODOCAL_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
               -fno-omit-frame-pointer -g -O1)

function(odocal_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${ODOCAL_ROOT}/include ${ODOCAL_ROOT}/src)
  target_compile_options(${name} PRIVATE ${FUZZ_FLAGS} -Wall -Wextra)
  target_link_options(${name} PRIVATE ${FUZZ_FLAGS})
  target_link_libraries(${name} PRIVATE Eigen3::Eigen Ceres::ceres glog::glog yaml-cpp)
endfunction()

# util's files.cc: the one open of user files (OpenInputFile), and the
# registry of temporaries it uses.
odocal_add_fuzzer(csv_fuzzer csv_fuzzer.cc ${ODOCAL_ROOT}/src/odocal/io/csv.cc
                  ${ODOCAL_ROOT}/src/odocal/io/csv_number.cc
                  ${ODOCAL_ROOT}/src/odocal/io/csv_scan.cc
                  ${ODOCAL_ROOT}/src/odocal/util/files.cc
                  ${ODOCAL_ROOT}/src/odocal/util/temporaries.cc)
# The manifest fuzzer links the parts below io and io itself, no more: that
# it links at all shows io needs nothing above it (docs/architecture.md).
file(GLOB ODOCAL_IO_SOURCES CONFIGURE_DEPENDS ${ODOCAL_ROOT}/src/odocal/util/*.cc
     ${ODOCAL_ROOT}/src/odocal/core/*.cc ${ODOCAL_ROOT}/src/odocal/io/*.cc)
odocal_add_fuzzer(manifest_fuzzer manifest_fuzzer.cc ${ODOCAL_IO_SOURCES})

# The bag fuzzers (docs/testing.md): the readers, the decoders and the import
# config. util, core, io, bag and ros are compiled once into an instrumented
# library (the parts below ros and ros itself: ros needs nothing above it),
# which each fuzzer links.
file(GLOB ODOCAL_BAG_FUZZ_SOURCES CONFIGURE_DEPENDS
     ${ODOCAL_ROOT}/src/odocal/util/*.cc ${ODOCAL_ROOT}/src/odocal/core/*.cc
     ${ODOCAL_ROOT}/src/odocal/io/*.cc ${ODOCAL_ROOT}/src/odocal/bag/*.cc
     ${ODOCAL_ROOT}/src/odocal/ros/*.cc)
add_library(odocal_fuzz_parts STATIC ${ODOCAL_BAG_FUZZ_SOURCES})
target_include_directories(odocal_fuzz_parts PUBLIC ${ODOCAL_ROOT}/include
                           ${ODOCAL_ROOT}/src)
target_compile_options(odocal_fuzz_parts PRIVATE
  -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer -g -O1)
target_link_libraries(odocal_fuzz_parts PUBLIC Eigen3::Eigen Ceres::ceres
                      glog::glog yaml-cpp sqlite3 zstd lz4 bz2)
# The relative-motions fuzzer links the same library: util, core and io are
# compiled once for it and the bag fuzzers.
foreach(fuzzer mcap_fuzzer sqlite_fuzzer ros1_fuzzer decoder_fuzzer
               import_config_fuzzer motions_fuzzer)
  odocal_add_fuzzer(${fuzzer} ${fuzzer}.cc)
  target_link_libraries(${fuzzer} PRIVATE odocal_fuzz_parts)
endforeach()
