thor_add_test(algos_test SOURCES advantage_test.cc LABELS unit)
thor_add_test(trpo_test SOURCES trpo_test.cc LABELS unit)
set_source_files_properties(trpo_test.cc PROPERTIES COMPILE_OPTIONS -Wno-uninitialized)
