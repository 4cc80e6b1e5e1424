// Facts about the binary recorded in every run directory.
#ifndef THOR_CORE_BUILD_INFO_H_
#define THOR_CORE_BUILD_INFO_H_

namespace thor {

// Git commit the binary was built from ("<sha>-dirty" with uncommitted changes, "unknown" outside git).
const char* GitCommit();

// The widest vector instructions the binary was compiled for (with THOR_NATIVE, the build machine's).
// Runs agree to the last bit only between binaries of the same commit and the same set: Eigen's
// reductions sum in vector-width order, so an AVX-512 build and an AVX2 build of one commit round
// differently and their trajectories part after some iterations.
inline const char* VectorIsa() {
#if defined(__AVX512F__)
  return "avx512f";
#elif defined(__AVX2__) && defined(__FMA__)
  return "avx2+fma";
#elif defined(__AVX2__)
  return "avx2";
#elif defined(__AVX__)
  return "avx";
#elif defined(__SSE2__)
  return "sse2";
#else
  return "scalar";
#endif
}

}  // namespace thor

#endif  // THOR_CORE_BUILD_INFO_H_
