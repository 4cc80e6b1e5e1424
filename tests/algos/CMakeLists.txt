thor_add_test(algos_test SOURCES advantage_test.cc LABELS unit)
thor_add_test(oracle_fit_test SOURCES oracle_fit_test.cc LABELS unit)
