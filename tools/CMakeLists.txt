target_sources(thor_cli PRIVATE
  exp_command.cc
  env_command.cc
  main.cc
  theory_command.cc
  train_command.cc
)
