thor_add_test(core_test
  SOURCES rng_test.cc json_config_test.cc config_fields_test.cc logger_test.cc file_io_test.cc number_text_test.cc progress_test.cc
          run_dir_test.cc stats_test.cc product_blocking_test.cc memory_test.cc thread_pool_test.cc dir_lock_test.cc
  LABELS unit)
thor_add_test(cli_test SOURCES cli_test.cc LABELS integration)
add_dependencies(cli_test thor_cli)
