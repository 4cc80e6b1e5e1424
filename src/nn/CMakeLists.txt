target_sources(thor PRIVATE
  adam.cc
  mlp.cc
)
