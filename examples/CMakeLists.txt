# Programs written as a user would: public headers (include/thor) and the thor library only.
add_executable(custom_task custom_task.cc)
target_link_libraries(custom_task PRIVATE thor::thor thor_options)

if(THOR_BUILD_TESTS)
  # the example must build and THOR must beat TRPO-GAE on its task (its exit code says so)
  add_test(NAME example_custom_task COMMAND custom_task ${PROJECT_BINARY_DIR}/example_runs 15)
  set_tests_properties(example_custom_task PROPERTIES LABELS integration)
endif()
