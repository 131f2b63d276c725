// Portable random numbers for grains and their bonds.
//
// The C++ standard fixes the output of std::mt19937_64 bit for bit, but not the algorithms of
// std::uniform_real_distribution, std::normal_distribution and the others: the same seed gives
// different grains on libstdc++, libc++ and MSVC. So the distributions here are written out on
// top of the raw 64-bit engine, and every draw is a documented function of the seed. The integer
// stream and the uniforms are identical everywhere; draws that go through log, pow, sin or cos
// are identical wherever the C library rounds those alike (it may differ in the last bit).
//
// Streams: a run never shares one engine between independent uses. Each use (a grain's
// orientation, its omitted balls, its bond strengths; grain i of a population) gets its own
// engine seeded by derive_seed(seed, stream), so that changing one part of a scene (say the
// flaw scheme) leaves the others (the orientations) unchanged, and a population's grains are
// the same for any number of threads.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <random>

namespace clastic::dem {

/// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mix with full avalanche.
[[nodiscard]] constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// Seed of sub-stream `stream` of `seed`. Distinct (seed, stream) pairs give unrelated seeds.
[[nodiscard]] constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  return splitmix64(splitmix64(seed) ^ splitmix64(~stream));
}

/// Named sub-streams of a grain's seed.
enum class GrainStream : std::uint64_t { Orientation = 1, Omission = 2, Strength = 3 };

/// A 64-bit Mersenne Twister with distributions defined here (see the file comment).
class Rng {
public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  Rng(std::uint64_t seed, GrainStream s) : engine_(derive_seed(seed, std::uint64_t(s))) {}

  /// Raw 64 bits.
  std::uint64_t bits() { return engine_(); }
  /// Uniform on [0, 1): the top 53 bits scaled by 2^-53 (exact in double).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform on (0, 1): never 0, so that log(u) is finite.
  double uniform_open() { return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53; }
  /// Uniform on [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// True with probability p (p outside [0, 1] behaves as clamped).
  bool bernoulli(double p) { return uniform() < p; }
  /// Uniform integer on [0, n), n > 0, without modulo bias (rejection of the top remainder).
  std::uint64_t index(std::uint64_t n);
  /// Standard normal by the Marsaglia polar method (only sqrt and log: no trigonometry).
  double normal();
  /// Weibull with modulus m and scale 1 by inversion: (-ln U)^(1/m), U on (0, 1).
  double weibull(double m);
  /// A uniformly distributed rotation (Haar measure on SO(3)) from a uniform unit quaternion
  /// (Shoemake 1992, Graphics Gems III: "Uniform random rotations").
  Eigen::Matrix3d rotation();

private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

} // namespace clastic::dem
