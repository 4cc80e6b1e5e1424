thor_add_test(nn_test SOURCES mlp_test.cc LABELS unit)
