target_sources(odocal PRIVATE simulation.cc relative_motions.cc)
