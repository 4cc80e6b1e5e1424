target_sources(thor PRIVATE
  adam.cc
  dense_kernels.cc
  mlp.cc
  obs_filter.cc
  optim.cc
  policy.cc
)
# GCC 12 reports -Wuninitialized false positives inside its AVX-512 intrinsics when inlining Eigen's
# vectorised exp (pexp_double); silenced for the files that use it so that -Werror builds pass.
set_source_files_properties(mlp.cc policy.cc obs_filter.cc TARGET_DIRECTORY thor PROPERTIES COMPILE_OPTIONS -Wno-uninitialized)
# The kernels are written for fused multiply-adds: contraction is allowed here (results stay
# deterministic for a given build), unlike in the dynamics, which must match Gymnasium bit for bit.
# -Wno-psabi: without -march=native GCC warns that the 64-byte vectors change the ABI; they never cross
# this file's boundary.
set_source_files_properties(dense_kernels.cc TARGET_DIRECTORY thor PROPERTIES COMPILE_OPTIONS
                            "-ffp-contract=fast;-Wno-psabi")
