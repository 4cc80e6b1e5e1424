target_sources(thor PRIVATE
  claims.cc
  curves.cc
  experiment_config.cc
  expert_check.cc
  expert_rollout.cc
  form_decision.cc
  iteration_cost.cc
  learning_check.cc
  oracle_check.cc
  oracle_pipeline.cc
  sweep_comparison.cc
  sweep_status.cc
  sweep_oracle_check.cc
  plateau.cc
  plot.cc
  sweep.cc
)
