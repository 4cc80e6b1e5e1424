# One benchmark executable per file, linked with thor (built with -DTHOR_BUILD_BENCH=ON).
if(THOR_WITH_MUJOCO)
  add_executable(mujoco_bench mujoco_bench.cc)
  target_link_libraries(mujoco_bench PRIVATE thor benchmark::benchmark thor_options)
endif()
