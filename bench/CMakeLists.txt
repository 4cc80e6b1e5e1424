# One benchmark executable per file (built with -DTHOR_BUILD_BENCH=ON).
add_executable(envs_bench envs_bench.cc)
target_link_libraries(envs_bench PRIVATE thor benchmark::benchmark thor_options)
