target_sources(thor PRIVATE
  adam.cc
  mlp.cc
  obs_filter.cc
  optim.cc
  policy.cc
)
# GCC 12 reports -Wuninitialized false positives inside its AVX-512 intrinsics when inlining Eigen's
# vectorised exp (pexp_double); silenced for the files that use it so that -Werror builds pass.
set_source_files_properties(mlp.cc policy.cc obs_filter.cc PROPERTIES COMPILE_OPTIONS -Wno-uninitialized)
