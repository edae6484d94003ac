target_sources(odocal PRIVATE
  config.cc
  messages.cc
  report.cc
  runs.cc
  wheel_logs.cc)
# The bag part's readers (OpenBag, MessageDecoder, FieldPath) come with the
# bag branch; until they are in the tree, ImportBag and DescribeBag say that
# the build has no readers (bag_readers_missing.cc).
file(GLOB ODOCAL_BAG_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/../bag/*.cc)
if(ODOCAL_BAG_SOURCES)
  target_sources(odocal PRIVATE bag_import.cc)
else()
  target_sources(odocal PRIVATE bag_readers_missing.cc)
endif()
