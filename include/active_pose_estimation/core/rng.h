// The one random generator of the package: xoshiro256++ seeded through splitmix64.
//
// Every random choice (planner, world noise, random scenes) draws from an Rng that the caller
// constructs from a seed, so a run is reproducible from its seed. Satisfies
// UniformRandomBitGenerator, so it also works with <random> distributions.
#pragma once

#include <cstdint>
#include <limits>

namespace ape {

// The named streams of an episode's seed: each random part of one episode draws from its own
// generator, seeded by Rng::derive(episode_seed, stream), so that changing one part (another
// planner, another world) leaves the others' draws as they were. ape_experiment and the nodes
// use the same streams, so a goal's seed reproduces the tool's episode of that seed.
enum class SeedStream : uint64_t {
  kScene = 0,           // a random scene's poses (randomScene)
  kSearchPlanner = 1,   // the search's planner
  kWorldNoise = 2,      // the world's observation noise: grid-world flips, the camera's noise
  kDistractors = 3,     // which letters a random scene's distractors are
  kPoseWorldNoise = 4,  // the grid world's flips in the pose phase
  kPosePlanner = 5,     // the pose estimation's planner
};

class Rng {
 public:
  using result_type = uint64_t;

  explicit Rng(uint64_t seed = 0) { reseed(seed); }

  void reseed(uint64_t seed) {
    for (auto& w : s_) w = splitmix64(seed);
  }

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<uint64_t>::max(); }

  result_type operator()() {
    const uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias < n / 2^64).
  uint32_t uniformInt(uint32_t n) {
    return static_cast<uint32_t>((static_cast<unsigned __int128>((*this)()) * n) >> 64);
  }
  // Uniform double in [0, 1).
  double uniform01() { return ((*this)() >> 11) * 0x1.0p-53; }
  bool bernoulli(double p) { return uniform01() < p; }
  // Standard normal (mean 0, variance 1): the ziggurat method (Marsaglia and Tsang 2000, with
  // Doornik's 2005 correction: the box and the sign come from independent bits). One
  // 64-bit draw for 98.8 % of the samples; src/core/rng.cpp.
  double normal();

  // A seed derived from this seed and a stream id, for independent sub-generators.
  static uint64_t derive(uint64_t seed, uint64_t stream) {
    uint64_t x = seed ^ (0xD1B54A32D192ED03ull * (stream + 1));
    return splitmix64(x);
  }
  // The seed of one named stream of an episode's seed.
  static uint64_t derive(uint64_t seed, SeedStream stream) {
    return derive(seed, static_cast<uint64_t>(stream));
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static uint64_t splitmix64(uint64_t& x) {
    uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  uint64_t s_[4];
};

}  // namespace ape
