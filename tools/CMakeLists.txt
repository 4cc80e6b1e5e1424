target_sources(thor_cli PRIVATE
  main.cc
  theory_command.cc
)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # see src/tabular/CMakeLists.txt (GCC 12 false positive in avx512fintrin.h)
  set_source_files_properties(theory_command.cc DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
