// Reproducible randomness: the same seed gives the same numbers, bit for bit, on every machine.
//
// std::mt19937_64 is portable but std::normal_distribution is not (each standard library uses
// its own algorithm), so seanav has its own generator and normal sampler:
//  - Rng: xoshiro256** (Blackman & Vigna, "Scrambled linear pseudorandom number generators",
//    ACM TOMS 47(4), 2021), state seeded through SplitMix64 as its authors recommend.
//  - Normal(): the Marsaglia polar method (Marsaglia & Bray, SIAM Review 6(3), 1964), using only
//    +, *, /, sqrt (exact in IEEE 754) and log. log is the one libm call: glibc's is correctly
//    rounded in practice; a different libm could differ in the last bit.
//  - StreamSeed(): one independent seed per (scenario, run, stream name), by hashing, so adding a
//    sensor never changes the numbers another sensor draws.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string_view>

namespace seanav::sim {

/// 64-bit FNV-1a hash of a byte string (Fowler, Noll, Vo), then the SplitMix64 finalizer.
std::uint64_t HashString(std::string_view s);

/// The seed of one random stream: hash of (scenario name, run index, stream name). Streams with
/// different names are independent; the same triple always gives the same seed.
std::uint64_t StreamSeed(std::string_view scenario, std::uint64_t run, std::string_view stream);

class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  /// Uniform 64-bit integer.
  std::uint64_t NextU64();
  /// Uniform in [0, 1) with 53 random bits.
  double Uniform();
  /// Standard normal N(0, 1).
  double Normal();
  /// Three independent standard normals.
  Eigen::Vector3d Normal3() {
    const double x = Normal();
    const double y = Normal();
    const double z = Normal();
    return {x, y, z};
  }

 private:
  std::uint64_t s_[4];
  bool have_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace seanav::sim
