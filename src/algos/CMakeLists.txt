target_sources(thor PRIVATE
  advantage.cc
  oracle.cc
  oracle_file.cc
  oracle_fit.cc
)
