# the inputs found by the fuzz harnesses, fed to the loaders as the harnesses do (fuzz/targets.cc)
thor_add_test(fuzz_regression_test
  SOURCES fuzz_regression_test.cc ${PROJECT_SOURCE_DIR}/fuzz/targets.cc
  LABELS unit)
target_include_directories(fuzz_regression_test PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
