target_sources(thor PRIVATE
  coverage_demos.cc
  experiment_config.cc
  expert_rollout.cc
  iteration_cost.cc
  learning_check.cc
  oracle_check.cc
  oracle_discounts.cc
  oracle_pipeline.cc
  sweep_oracle_check.cc
  plateau.cc
  sweep.cc
)
