set(THOR_TABULAR_SOURCES
  finite_mdp.cc
  garnet.cc
  k_step.cc
  delayed_cost_mdp.cc
  lower_bound_chain.cc
  mdp_json.cc
  sweep.cc
)
target_sources(thor PRIVATE ${THOR_TABULAR_SOURCES})
# GCC 12 reports false -Wmaybe-uninitialized in its own avx512fintrin.h when Eigen's AVX-512
# reductions are inlined (GCC bug 105593, _mm512_undefined_pd); silence it here only, so that
# THOR_WERROR builds pass.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(${THOR_TABULAR_SOURCES} DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
