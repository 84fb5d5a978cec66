// Rng: a small, portable, serialisable random generator (xoshiro256**), the only source of
// randomness in the algorithm code. Its output is identical on every platform and compiler.
#pragma once

#include <array>
#include <cstdint>

namespace ribo {

class Rng {
 public:
  using State = std::array<std::uint64_t, 4>;

  // Expands `seed` with SplitMix64, so that nearby seeds give unrelated streams.
  explicit Rng(std::uint64_t seed = 0);

  // Restores a generator from State(); the streams continue identically.
  static Rng FromState(const State& state);
  const State& state() const { return state_; }

  std::uint64_t NextU64();
  // Uniform in [0, 1), 53 random bits.
  double Uniform();
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer in [0, n); REQUIRES: n > 0. Unbiased (rejection).
  std::uint64_t Below(std::uint64_t n);
  // True with probability p.
  bool Chance(double p) { return Uniform() < p; }
  // Standard normal deviate (Marsaglia's polar method; no cached second value, so the state
  // alone determines the stream).
  double Normal();

  // A seed for an independent stream derived from this one's seed and a label, for example
  // one per run of a sweep. Pure: does not advance this generator.
  static std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t label);

  bool operator==(const Rng&) const = default;

 private:
  State state_{};
};

}  // namespace ribo
