target_sources(thor PRIVATE
  acrobot.cc
  builtin.cc
  cartpole.cc
  copy_memory.cc
  env.cc
  mountain_car.cc
  registry.cc
  replay.cc
  return_range.cc
  sparse_reward.cc
  vector_env.cc
)

if(THOR_WITH_MUJOCO)
  add_subdirectory(mujoco)
endif()
