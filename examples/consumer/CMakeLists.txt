# A standalone project that uses an installed odocal package:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-consumer
#   build-consumer/odocal_consumer DATASET_DIR
# where <prefix> is where `cmake --install <odocal build> --prefix <prefix>`
# put odocal. See docs/fleet.md.
cmake_minimum_required(VERSION 3.16)
project(odocal_consumer LANGUAGES CXX)

find_package(odocal 0.1 REQUIRED)

add_executable(odocal_consumer main.cc)
target_link_libraries(odocal_consumer PRIVATE odocal::odocal)
