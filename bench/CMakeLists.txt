# One executable per benchmark file, built with -DTHOR_BUILD_BENCH=ON.
foreach(name trpo_bench)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE thor benchmark::benchmark thor_options)
endforeach()
