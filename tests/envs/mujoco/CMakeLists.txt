thor_add_test(mujoco_envs_test
  SOURCES bare_stepping_test.cc model_test.cc model_sizes_test.cc mujoco_env_test.cc tasks_test.cc conformance_test.cc
          golden_test.cc
  LABELS unit)
# own executable: it replaces the global operator new
thor_add_test(mujoco_step_alloc_test SOURCES step_alloc_test.cc ../../testing/allocation_counter.cc LABELS unit)
# the model sizes' use measured over longer rollouts from wilder starts (minutes)
thor_add_test(mujoco_sizes_long_test SOURCES model_sizes_test.cc LABELS slow)
target_compile_definitions(mujoco_sizes_long_test PRIVATE THOR_LONG_SIZES=1)
