target_sources(odocal PRIVATE track_design.cc)
