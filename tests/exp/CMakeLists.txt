thor_add_test(exp_test
  SOURCES experiment_config_test.cc expert_rollout_test.cc expert_until_plateau_test.cc iteration_cost_test.cc
          oracle_check_test.cc plateau_test.cc sweep_test.cc coverage_demos_test.cc oracle_discounts_test.cc
  LABELS unit)
thor_add_test(cost_cli_test SOURCES cost_cli_test.cc LABELS integration)
add_dependencies(cost_cli_test thor_cli)
thor_add_test(oracle_cli_test SOURCES oracle_cli_test.cc LABELS integration)
add_dependencies(oracle_cli_test thor_cli)
thor_add_test(reproduce_cli_test SOURCES reproduce_cli_test.cc LABELS integration)
add_dependencies(reproduce_cli_test thor_cli)
thor_add_test(sweep_finished_test SOURCES sweep_finished_test.cc LABELS integration)
add_dependencies(sweep_finished_test thor_cli)
thor_add_test(mpi_sweep_test SOURCES mpi_sweep_test.cc LABELS integration)
add_dependencies(mpi_sweep_test thor_cli)
