# libFuzzer harnesses, one per loader of outside input (docs/fuzzing.md). Configure with clang and
# -DTHOR_BUILD_FUZZ=ON (usually with -DTHOR_SANITIZE=address,undefined); scripts/fuzz.sh does both.

# the loaders as the harnesses call them (targets.h); tests/fuzz builds them too
add_library(thor_fuzz_targets STATIC targets.cc)
target_link_libraries(thor_fuzz_targets PUBLIC thor PRIVATE thor_options)
target_include_directories(thor_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

function(thor_add_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE thor_fuzz_targets thor_options)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

thor_add_fuzzer(checkpoint_fuzz)
thor_add_fuzzer(oracle_file_fuzz)
thor_add_fuzzer(experiment_config_fuzz)
thor_add_fuzzer(train_config_fuzz)
thor_add_fuzzer(mdp_json_fuzz)
thor_add_fuzzer(replay_actions_fuzz)
thor_add_fuzzer(demonstrations_raw_fuzz)
thor_add_fuzzer(demonstrations_struct_fuzz)
# the generator writes HDF5 files itself
target_include_directories(demonstrations_struct_fuzz PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(demonstrations_struct_fuzz PRIVATE ${HDF5_C_LIBRARIES})
