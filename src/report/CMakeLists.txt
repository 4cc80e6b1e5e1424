target_sources(thor PRIVATE
  claims.cc
  curves.cc
  expert_check.cc
  form_decision.cc
  oracle_check_section.cc
  plot.cc
  setting_grid.cc
  sweep_comparison.cc
  sweep_status.cc
)
