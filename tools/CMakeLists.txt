target_sources(thor_cli PRIVATE
  env_command.cc
  exp_command.cc
  main.cc
  oracle_command.cc
  theory_command.cc
  train_command.cc
)
