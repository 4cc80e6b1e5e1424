# One executable per *_bench.cc, built with -DTHOR_BUILD_BENCH=ON.
function(thor_add_bench name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE thor benchmark::benchmark thor_options)
endfunction()

thor_add_bench(envs_bench)
thor_add_bench(tabular_bench)
thor_add_bench(trpo_bench)
if(THOR_WITH_MUJOCO)
  thor_add_bench(mujoco_bench)
endif()
