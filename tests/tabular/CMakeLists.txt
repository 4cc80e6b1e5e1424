set(THOR_TABULAR_TEST_SOURCES
  finite_mdp_test.cc garnet_test.cc k_step_test.cc lower_bound_chain_test.cc sweep_test.cc
  mdp_json_test.cc delayed_cost_mdp_test.cc theory_report_test.cc)
thor_add_test(tabular_test SOURCES ${THOR_TABULAR_TEST_SOURCES} LABELS unit)
thor_add_test(theory_cli_test SOURCES theory_cli_test.cc LABELS integration)
add_dependencies(theory_cli_test thor_cli)
