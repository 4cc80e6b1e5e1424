thor_add_test(algos_test SOURCES advantage_test.cc LABELS unit)
thor_add_test(trpo_test SOURCES trpo_test.cc LABELS unit)
set_source_files_properties(trpo_test.cc PROPERTIES COMPILE_OPTIONS -Wno-uninitialized)
thor_add_test(oracle_fit_test SOURCES oracle_fit_test.cc LABELS unit)
