target_sources(thor PRIVATE
  acrobot.cc
  builtin.cc
  cartpole.cc
  env.cc
  mountain_car.cc
  registry.cc
  sparse_reward.cc
  vector_env.cc
)
