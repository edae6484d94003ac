target_sources(odocal PRIVATE methods.cc plausibility.cc)
