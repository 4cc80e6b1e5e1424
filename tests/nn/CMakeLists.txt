thor_add_test(nn_test SOURCES mlp_test.cc policy_test.cc optim_test.cc obs_filter_test.cc dense_kernels_test.cc LABELS unit)
# GCC 12 bug 105593 (false -Wuninitialized inside its AVX-512 intrinsics); dense_kernels_test.cc hits it
# at -O1 with the sanitizers (scripts/sanitize.sh)
set_source_files_properties(mlp_test.cc policy_test.cc optim_test.cc dense_kernels_test.cc
                            PROPERTIES COMPILE_OPTIONS -Wno-uninitialized)
thor_add_test(adam_test SOURCES adam_test.cc LABELS unit)
