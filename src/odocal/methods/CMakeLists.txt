target_sources(odocal PRIVATE methods.cc plausibility.cc plausibility_steps.cc)
