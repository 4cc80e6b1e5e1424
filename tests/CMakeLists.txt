# thor_add_test(NAME SOURCES a_test.cc ... LABELS unit|integration|slow)
function(thor_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE thor thor_testing GTest::gtest GTest::gmock GTest::gtest_main thor_options)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

# Shared test harnesses (tests/testing/).
add_library(thor_testing STATIC testing/run_cli.cc)
target_include_directories(thor_testing PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(thor_testing PUBLIC thor PRIVATE thor_options)
target_compile_definitions(thor_testing PUBLIC
  THOR_CLI_PATH="$<TARGET_FILE:thor_cli>" THOR_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

add_subdirectory(core)
add_subdirectory(envs)
add_subdirectory(nn)
add_subdirectory(algos)
add_subdirectory(exp)
