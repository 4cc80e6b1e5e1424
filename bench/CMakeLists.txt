# One executable per *_bench.cc, built with -DTHOR_BUILD_BENCH=ON.
function(thor_add_bench name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE thor benchmark::benchmark thor_options)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 false positive in avx512fintrin.h (see src/tabular/CMakeLists.txt)
    target_compile_options(${name} PRIVATE -Wno-maybe-uninitialized)
  endif()
endfunction()

thor_add_bench(tabular_bench)
