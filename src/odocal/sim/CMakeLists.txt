target_sources(odocal PRIVATE simulation.cc)
