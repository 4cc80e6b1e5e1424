target_sources(thor PRIVATE
  mlp.cc
)
