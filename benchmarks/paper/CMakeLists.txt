# The seed paper's simulation studies (docs/results.md). Studies, not tests:
# built with the benchmarks, never registered with ctest. Run them with
# benchmarks/paper/run_studies.sh.
add_executable(paper_studies paper_studies.cc)
target_include_directories(paper_studies PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(paper_studies PRIVATE odocal)
odocal_set_warnings(paper_studies)
