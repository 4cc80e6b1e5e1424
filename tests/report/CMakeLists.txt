thor_add_test(report_test
  SOURCES claims_test.cc curves_test.cc expert_check_test.cc form_decision_test.cc oracle_check_section_test.cc
          plot_test.cc sweep_status_test.cc
  LABELS unit)
thor_add_test(sweep_comparison_test SOURCES sweep_comparison_test.cc LABELS integration)
add_dependencies(sweep_comparison_test thor_cli)
