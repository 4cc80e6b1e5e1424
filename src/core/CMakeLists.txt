target_sources(thor PRIVATE
  check.cc
  config_fields.cc
  data_files.cc
  file_io.cc
  format.cc
  json_config.cc
  logger.cc
  number_text.cc
  progress.cc
  rng.cc
  run_dir.cc
  stats.cc
)
