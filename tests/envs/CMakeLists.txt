thor_add_test(envs_test
  SOURCES acrobot_test.cc cartpole_test.cc env_test.cc golden_test.cc mountain_car_test.cc registry_test.cc
          return_range_test.cc sparse_reward_test.cc vector_env_test.cc identity_env_test.cc lqr_env_test.cc
          copy_memory_test.cc
  LABELS unit)
# replaces the global operator new to count allocations, so it gets its own binary
thor_add_test(vector_env_alloc_test SOURCES vector_env_alloc_test.cc ../testing/allocation_counter.cc LABELS unit)
thor_add_test(env_cli_test SOURCES env_cli_test.cc LABELS integration)
add_dependencies(env_cli_test thor_cli)
