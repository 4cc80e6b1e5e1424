# thor_add_test(NAME SOURCES a_test.cc ... LABELS unit|integration|slow)
function(thor_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE thor thor_testing GTest::gtest GTest::gmock GTest::gtest_main thor_options)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

# Shared test harnesses (tests/testing/).
add_library(thor_testing STATIC testing/run_cli.cc testing/run_files.cc testing/kill_harness.cc testing/thread_ranks.cc
                                envs/identity_env.cc
                                envs/lqr_env.cc)
target_include_directories(thor_testing PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(thor_testing PUBLIC thor GTest::gtest PRIVATE thor_options)
target_compile_definitions(thor_testing PUBLIC
  THOR_CLI_PATH="$<TARGET_FILE:thor_cli>")
# the launcher of the tests over MPI ranks; without MPI they skip, saying so
if(THOR_HAVE_MPI AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(thor_testing PRIVATE THOR_MPIEXEC="${MPIEXEC_EXECUTABLE}")
else()
  target_compile_definitions(thor_testing PRIVATE THOR_MPIEXEC="")
  message(STATUS "the tests over MPI ranks (mpi_*_test) will skip: no MPI in this build")
endif()

add_subdirectory(core)
add_subdirectory(data)
add_subdirectory(envs)
if(THOR_WITH_MUJOCO)
  add_subdirectory(envs/mujoco)
endif()
add_subdirectory(nn)
add_subdirectory(algos)
add_subdirectory(exp)
add_subdirectory(report)
add_subdirectory(tabular)
add_subdirectory(fuzz)

# The include graph: #include arrows between modules point down only (cmake/CheckIncludeGraph.cmake).
add_test(NAME include_graph
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckIncludeGraph.cmake)
set_tests_properties(include_graph PROPERTIES LABELS unit)
# the check itself fails on a tree with upward arrows (algos -> exp, exp -> report) and a same-level
# arrow, naming each
add_test(NAME include_graph_rejects_violations
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/include_graph/violations
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckIncludeGraph.cmake)
set_tests_properties(include_graph_rejects_violations PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "3 forbidden arrow.*algos -> exp points up.*exp -> report points up.*nn -> envs joins two modules of level 1")

# the analysis scripts of scripts/ that the results' documents quote (pytest, Debian's python)
if(Python_FOUND)
  add_test(NAME scripts_tests
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/scripts)
  # the shell scripts' tests run the CLI itself
  set_tests_properties(scripts_tests PROPERTIES LABELS unit TIMEOUT 120
                       ENVIRONMENT THOR_BIN=$<TARGET_FILE:thor_cli>)
endif()
