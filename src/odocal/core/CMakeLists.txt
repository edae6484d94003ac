target_sources(odocal PRIVATE types.cc odometry.cc commanded_square.cc)
