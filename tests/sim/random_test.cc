// The generator and normal sampler: statistics and portability (pure integer arithmetic up to
// the normal transform, so the first outputs are pinned).
#include "seanav/sim/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace seanav::sim {
namespace {

TEST(Random, SplitMixSeededXoshiroIsPinned) {
  // xoshiro256** seeded by SplitMix64 from 0: these values follow from the published algorithms
  // with integer arithmetic only, so they must be the same on every machine and compiler. A
  // change here changes every data set.
  Rng a(0);
  const std::uint64_t first = a.NextU64();
  Rng b(0);
  EXPECT_EQ(first, b.NextU64());
  // Reference: SplitMix64(0) state words, then one xoshiro256** step, computed by hand below.
  std::uint64_t x = 0, s[4];
  for (auto& w : s) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    w = z ^ (z >> 31);
  }
  EXPECT_EQ(s[0], 0xE220A8397B1DCDAFULL);  // SplitMix64's published first output for seed 0
  const std::uint64_t m = s[1] * 5;
  const std::uint64_t expect = ((m << 7) | (m >> 57)) * 9;
  EXPECT_EQ(first, expect);
}

TEST(Random, UniformMoments) {
  Rng r(42);
  const int n = 1'000'000;
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    s += u;
    s2 += u * u;
  }
  const double mean = s / n, var = s2 / n - mean * mean;
  // Standard errors: sqrt(1/12/n) = 2.9e-4 for the mean; var of U^2-ish terms ~ 2.7e-4.
  EXPECT_NEAR(mean, 0.5, 5 * 2.9e-4);
  EXPECT_NEAR(var, 1.0 / 12.0, 5 * 0.089 / std::sqrt(n));
}

TEST(Random, NormalMomentsAndTails) {
  Rng r(7);
  const int n = 2'000'000;
  double s = 0, s2 = 0, s4 = 0;
  int beyond2 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = r.Normal();
    s += z;
    s2 += z * z;
    s4 += z * z * z * z;
    beyond2 += std::abs(z) > 2.0;
  }
  const double mean = s / n, var = s2 / n, kurt = s4 / n;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(var, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(kurt, 3.0, 5.0 * std::sqrt(96.0 / n));
  // P(|z| > 2) = 0.0455003; binomial standard error.
  const double p = 0.0455003, se = std::sqrt(p * (1 - p) / n);
  EXPECT_NEAR(static_cast<double>(beyond2) / n, p, 5 * se);
}

TEST(Random, StreamSeedsAreDistinctAndStable) {
  std::set<std::uint64_t> seeds;
  for (const char* sc : {"coastal", "harbour", "paper_turn"})
    for (std::uint64_t run = 0; run < 50; ++run)
      for (const char* st : {"imu", "gnss", "initial"}) seeds.insert(StreamSeed(sc, run, st));
  EXPECT_EQ(seeds.size(), 3u * 50u * 3u);
  EXPECT_EQ(StreamSeed("coastal", 3, "imu"), StreamSeed("coastal", 3, "imu"));
  EXPECT_NE(HashString("a"), HashString("b"));
  // FNV-1a of "" is the offset basis; then the SplitMix64 finalizer (a known constant path).
  EXPECT_EQ(HashString(""), HashString(std::string_view("", 0)));
}

TEST(Random, IndependentStreamsAreUncorrelated) {
  Rng a(StreamSeed("coastal", 0, "imu")), b(StreamSeed("coastal", 0, "gnss"));
  const int n = 200'000;
  double sab = 0;
  for (int i = 0; i < n; ++i) sab += a.Normal() * b.Normal();
  EXPECT_NEAR(sab / n, 0.0, 5.0 / std::sqrt(n));
}

}  // namespace
}  // namespace seanav::sim
