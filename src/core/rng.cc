#include "thor/core/rng.h"

#include <cmath>
#include <cstring>
#include <sstream>

#include "thor/core/check.h"
#include "thor/core/error.h"

namespace thor {

uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

uint64_t HashName(std::string_view name) {
  uint64_t h = 0xCBF29CE484222325ULL;
  for (unsigned char c : name) {
    h ^= c;
    h *= 0x100000001B3ULL;
  }
  return h;
}

uint64_t DeriveSeed(uint64_t parent, uint64_t stream) { return SplitMix64(parent ^ SplitMix64(stream)); }

uint64_t DeriveSeed(uint64_t parent, std::string_view stream_name) {
  return DeriveSeed(parent, HashName(stream_name));
}

void Rng::Seed(uint64_t seed) {
  seed_ = seed;
  engine_.seed(SplitMix64(seed));
  has_spare_ = false;
}

double Rng::Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

uint64_t Rng::UniformInt(uint64_t n) {
  THOR_CHECK_GT(n, 0u);
  // reject the top partial block so that every residue is equally likely
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  uint64_t x;
  do {
    x = engine_();
  } while (x >= limit);
  return x % n;
}

double Rng::Normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u, v, s;
  do {
    u = 2.0 * Uniform() - 1.0;
    v = 2.0 * Uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * factor;
  has_spare_ = true;
  return u * factor;
}

int Rng::Categorical(const double* weights, int n) {
  THOR_CHECK_GT(n, 0);
  double total = 0.0;
  for (int i = 0; i < n; ++i) total += weights[i];
  THOR_CHECK_GT(total, 0.0);
  const double target = Uniform() * total;
  double cumulative = 0.0;
  for (int i = 0; i < n; ++i) {
    cumulative += weights[i];
    if (target < cumulative) return i;
  }
  // rounding can leave target == total: return the last index with positive weight
  for (int i = n - 1; i >= 0; --i)
    if (weights[i] > 0.0) return i;
  return n - 1;
}


std::string Rng::SaveState() const {
  uint64_t spare_bits = 0;
  std::memcpy(&spare_bits, &spare_, sizeof(spare_bits));
  std::ostringstream out;
  out << seed_ << ' ' << int(has_spare_) << ' ' << spare_bits << ' ' << engine_;
  return out.str();
}

void Rng::RestoreState(const std::string& state) {
  std::istringstream in(state);
  uint64_t seed = 0, spare_bits = 0;
  int has_spare = 0;
  std::mt19937_64 engine;
  in >> seed >> has_spare >> spare_bits >> engine;
  Require(!in.fail() && (has_spare == 0 || has_spare == 1), "random stream state: malformed text");
  seed_ = seed;
  has_spare_ = has_spare != 0;
  std::memcpy(&spare_, &spare_bits, sizeof(spare_bits));
  engine_ = engine;
}

}  // namespace thor
