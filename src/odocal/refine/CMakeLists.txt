target_sources(odocal PRIVATE refinement.cc)
