target_sources(odocal PRIVATE files.cc svg_plot.cc temporaries.cc)
