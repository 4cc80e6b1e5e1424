target_sources(thor_cli PRIVATE
  cost_command.cc
  env_command.cc
  exp_command.cc
  main.cc
  oracle_command.cc
  report_command.cc
  theory_command.cc
  train_command.cc
)
