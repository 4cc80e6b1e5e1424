set(THOR_TABULAR_SOURCES
  finite_mdp.cc
  garnet.cc
  k_step.cc
  delayed_cost_mdp.cc
  lower_bound_chain.cc
  mdp_json.cc
  sweep.cc
  theory_report.cc
)
target_sources(thor PRIVATE ${THOR_TABULAR_SOURCES})
