# Programs written as a user would: public headers (include/thor) and the thor library only.
add_executable(custom_task custom_task.cc)
target_link_libraries(custom_task PRIVATE thor::thor thor_options)

if(THOR_BUILD_TESTS)
  # the example must build and THOR must beat TRPO-GAE on its task (its exit code says so)
  # from an empty directory each time: a finished run there would be read back, not trained again
  add_test(NAME example_custom_task_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${PROJECT_BINARY_DIR}/example_runs)
  set_tests_properties(example_custom_task_clean PROPERTIES FIXTURES_SETUP example_runs LABELS integration)
  add_test(NAME example_custom_task COMMAND custom_task ${PROJECT_BINARY_DIR}/example_runs 15)
  set_tests_properties(example_custom_task PROPERTIES FIXTURES_REQUIRED example_runs LABELS integration)
endif()
