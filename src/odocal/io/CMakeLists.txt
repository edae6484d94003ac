target_sources(odocal PRIVATE csv.cc dataset_loader.cc dataset_writer.cc optiodom_reader.cc run_counts.cc)
