thor_add_test(nn_test SOURCES mlp_test.cc policy_test.cc optim_test.cc obs_filter_test.cc dense_kernels_test.cc LABELS unit)
set_source_files_properties(mlp_test.cc policy_test.cc optim_test.cc PROPERTIES COMPILE_OPTIONS -Wno-uninitialized)
thor_add_test(adam_test SOURCES adam_test.cc LABELS unit)
