thor_add_test(nn_test SOURCES mlp_test.cc LABELS unit)
thor_add_test(adam_test SOURCES adam_test.cc LABELS unit)
