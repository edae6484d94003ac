target_sources(odocal PRIVATE calibration.cc report.cc)
