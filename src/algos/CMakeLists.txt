target_sources(thor PRIVATE
  advantage.cc
  checkpoint.cc
  critic.cc
  evaluate.cc
  mlp_oracle.cc
  oracle.cc
  oracle_file.cc
  oracle_fit.cc
  policy_search.cc
  rollout.cc
  trpo.cc
)
set_source_files_properties(trpo.cc critic.cc policy_search.cc rollout.cc PROPERTIES COMPILE_OPTIONS -Wno-uninitialized)
