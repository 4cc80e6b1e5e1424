target_sources(thor PRIVATE
  check.cc
  data_files.cc
  file_io.cc
  json_config.cc
  logger.cc
  number_text.cc
  progress.cc
  rng.cc
  run_dir.cc
)
