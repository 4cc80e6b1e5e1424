target_sources(thor PRIVATE
  curves.cc
  experiment_config.cc
  plot.cc
  sweep.cc
)
