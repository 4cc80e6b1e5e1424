target_sources(thor PRIVATE
  advantage.cc
  checkpoint.cc
  copy_sum.cc
  critic.cc
  evaluate.cc
  mlp_oracle.cc
  oracle.cc
  oracle_file.cc
  oracle_fit.cc
  policy_search.cc
  run_callback.cc
  rollout.cc
  run_memory.cc
  run_oracle.cc
  trpo.cc
)
# GCC 12 false positives inside its AVX-512 intrinsics (bug 105593) at -O2 with the sanitizers;
# TARGET_DIRECTORY: the thor target is declared in the top-level directory
set_source_files_properties(trpo.cc critic.cc policy_search.cc rollout.cc TARGET_DIRECTORY thor
                            PROPERTIES COMPILE_OPTIONS -Wno-uninitialized)
