thor_add_test(algos_test SOURCES advantage_test.cc LABELS unit)
