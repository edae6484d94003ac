target_sources(odocal PRIVATE files.cc printable_text.cc svg_plot.cc
               temporaries.cc)
