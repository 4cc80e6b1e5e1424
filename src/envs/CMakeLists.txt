target_sources(thor PRIVATE
  builtin.cc
  env.cc
  registry.cc
  sparse_reward.cc
)

if(THOR_WITH_MUJOCO)
  add_subdirectory(mujoco)
endif()
