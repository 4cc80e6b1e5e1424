// Seeded random streams. No global RNG: every consumer owns a thor::Rng derived from the run seed
// and a stream id by hashing, so that runs and purposes never share a stream (never `seed + i`).
// The samplers are written here, not taken from <random>, because std distributions differ between
// standard libraries and we want the same numbers everywhere.
#ifndef THOR_CORE_RNG_H_
#define THOR_CORE_RNG_H_

#include <cstdint>
#include <random>
#include <string>
#include <string_view>

namespace thor {

// SplitMix64 finaliser (Steele et al. 2014): a bijective 64-bit mixer.
uint64_t SplitMix64(uint64_t x);

// FNV-1a 64-bit hash of a stream name.
uint64_t HashName(std::string_view name);

// Seed of the child stream `stream` of `parent`: SplitMix64(parent ^ stream).
uint64_t DeriveSeed(uint64_t parent, uint64_t stream);
uint64_t DeriveSeed(uint64_t parent, std::string_view stream_name);

class Rng {
 public:
  explicit Rng(uint64_t seed = 0) { Seed(seed); }

  // Restarts the stream; the same seed always gives the same numbers.
  void Seed(uint64_t seed);
  uint64_t seed() const { return seed_; }
  uint64_t NextU64() { return engine_(); }

  // Uniform in [0, 1) with 53 random bits.
  double Uniform();
  // Uniform in [low, high).
  double Uniform(double low, double high) { return low + (high - low) * Uniform(); }
  // Uniform integer in [0, n), unbiased (rejection sampling); n > 0.
  uint64_t UniformInt(uint64_t n);
  // Standard normal by the Marsaglia polar method (spare value cached).
  double Normal();
  // Index drawn from unnormalised non-negative weights w[0..n).
  int Categorical(const double* weights, int n);

  // Independent generator for a named purpose, derived from this one's seed; does not advance it.
  Rng Child(std::string_view name) const { return Rng(DeriveSeed(seed_, name)); }

  std::mt19937_64& engine() { return engine_; }

  // The whole state (engine, seed, cached normal) as text, and back: a restored stream continues
  // exactly where the saved one stood. RestoreState throws thor::Error on malformed text.
  std::string SaveState() const;
  void RestoreState(const std::string& state);

 private:
  std::mt19937_64 engine_;
  uint64_t seed_ = 0;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace thor

#endif  // THOR_CORE_RNG_H_
