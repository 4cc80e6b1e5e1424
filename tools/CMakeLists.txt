target_sources(thor_cli PRIVATE
  main.cc
)
