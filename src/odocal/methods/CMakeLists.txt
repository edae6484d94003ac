target_sources(odocal PRIVATE methods.cc)
