target_sources(odocal PRIVATE closed_form.cc)
