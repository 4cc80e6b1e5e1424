thor_add_test(toy_envs_test SOURCES identity_env_test.cc lqr_env_test.cc LABELS unit)
