target_sources(thor_cli PRIVATE
  env_command.cc
  main.cc
  oracle_command.cc
)
