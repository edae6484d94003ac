# The bag part (docs/architecture.md): readers of ROS recordings (MCAP,
# rosbag2 sqlite3, ROS 1 bag) and the message decoder. The storage and
# compression libraries are Debian's (libsqlite3-dev libzstd-dev liblz4-dev
# libbz2-dev), linked by path so that the exported static library names them
# for consumers without imported targets.
foreach(lib sqlite3 zstd lz4 bz2)
  find_library(ODOCAL_${lib}_LIBRARY NAMES ${lib} REQUIRED)
  target_link_libraries(odocal PRIVATE ${ODOCAL_${lib}_LIBRARY})
endforeach()
foreach(header sqlite3.h zstd.h lz4frame.h bzlib.h)
  find_path(ODOCAL_${header}_DIR NAMES ${header} REQUIRED)
endforeach()
target_sources(odocal PRIVATE
  bag_file.cc
  bag_reader.cc
  builtin_definitions.cc
  crc32.cc
  decompress.cc
  field_path.cc
  mcap_reader.cc
  message_decoder.cc
  message_schema.cc
  ros1_reader.cc
  rosbag2_directory.cc
  sqlite_reader.cc)
