target_sources(thor PRIVATE
  builtin.cc
  env.cc
  registry.cc
  sparse_reward.cc
)
