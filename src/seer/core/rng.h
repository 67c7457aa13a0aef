// Seeded random number generator owned by a run or a component.
//
// seer never uses a global RNG. Each run owns an Rng seeded from its `seed`; components get their
// own streams with Derive(name), so adding a draw in one component does not shift the draws of
// another. The generator is xoshiro256** (Blackman & Vigna) seeded through splitmix64; the
// distributions below are written here so that results do not depend on the standard library's
// unspecified distribution algorithms. State() / SetState() make checkpoints bit-exact.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace seer {

class Rng {
 public:
  using State = std::array<uint64_t, 4>;

  explicit Rng(uint64_t seed = 0) { Seed(seed); }

  void Seed(uint64_t seed);

  // A new generator whose stream is determined by this generator's seed history and `name`
  // (does not advance this generator).
  Rng Derive(std::string_view name) const;

  // Uniform 64-bit word.
  uint64_t Next();
  // Uniform integer in [0, n), unbiased (Lemire's method). n must be > 0.
  uint64_t Below(uint64_t n);
  // Uniform integer in [lo, hi], both inclusive (Python's random.randint convention).
  int64_t IntInclusive(int64_t lo, int64_t hi);
  // Uniform double in [0, 1) with 53 random bits.
  double Uniform();
  // Uniform double in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Standard normal (Box–Muller; one value per call, so the state is only the four words).
  double Normal();
  bool Bernoulli(double p) { return Uniform() < p; }

  const State& state() const { return s_; }
  void set_state(const State& s) { s_ = s; }

 private:
  State s_{};
};

// splitmix64 step: a well-mixed 64-bit function, used for seeding and hashing seeds.
uint64_t SplitMix64(uint64_t& x);

}  // namespace seer
