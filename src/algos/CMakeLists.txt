target_sources(thor PRIVATE
  advantage.cc
  oracle.cc
)
