// Fixed-capacity bit sets over grid cells or voxels, the inner data type of the planners.
//
// A BitMask<W> holds W * 64 bits, one per cell index (x + width * y, or for voxels
// x + width * (y + height * z)). Every operation touches all W words, with no branches on
// the grid size, so masks are plain values: cheap to copy into a simulation state.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace ape {

template <int W>
struct BitMask {
  static constexpr int kWords = W;
  static constexpr int kCapacity = W * 64;

  std::array<uint64_t, W> words{};

  void set(int i) { words[i >> 6] |= uint64_t{1} << (i & 63); }
  void reset(int i) { words[i >> 6] &= ~(uint64_t{1} << (i & 63)); }
  bool test(int i) const { return (words[i >> 6] >> (i & 63)) & 1u; }
  void clear() { words.fill(0); }

  int count() const {
    int n = 0;
    for (uint64_t w : words) n += __builtin_popcountll(w);
    return n;
  }
  bool any() const {
    uint64_t acc = 0;
    for (uint64_t w : words) acc |= w;
    return acc != 0;
  }
  bool none() const { return !any(); }
  // True when every bit of this mask is also set in `other`.
  bool subsetOf(const BitMask& other) const {
    uint64_t acc = 0;
    for (int k = 0; k < W; ++k) acc |= words[k] & ~other.words[k];
    return acc == 0;
  }
  bool intersects(const BitMask& other) const {
    uint64_t acc = 0;
    for (int k = 0; k < W; ++k) acc |= words[k] & other.words[k];
    return acc != 0;
  }

  BitMask& operator|=(const BitMask& o) {
    for (int k = 0; k < W; ++k) words[k] |= o.words[k];
    return *this;
  }
  BitMask& operator&=(const BitMask& o) {
    for (int k = 0; k < W; ++k) words[k] &= o.words[k];
    return *this;
  }
  friend BitMask operator|(BitMask a, const BitMask& b) { return a |= b; }
  friend BitMask operator&(BitMask a, const BitMask& b) { return a &= b; }
  // a & ~b
  friend BitMask andNot(const BitMask& a, const BitMask& b) {
    BitMask r;
    for (int k = 0; k < W; ++k) r.words[k] = a.words[k] & ~b.words[k];
    return r;
  }
  friend bool operator==(const BitMask& a, const BitMask& b) { return a.words == b.words; }
  friend bool operator!=(const BitMask& a, const BitMask& b) { return !(a == b); }

  // A 64-bit hash of the set bits (splitmix64 finaliser over the words); equal masks give
  // equal hashes. Used as the observation key in the planner's tree.
  uint64_t hash() const { return hashWords(words.data(), W); }

  // A hash of the first n words only (for masks whose higher words are known to be zero;
  // not equal to hash() of the same mask: use one or the other for a set of keys).
  static uint64_t hashWords(const uint64_t* w, int n) {
    uint64_t h = 0x9E3779B97F4A7C15ull;
    for (int k = 0; k < n; ++k) {
      h ^= w[k] + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      h ^= h >> 31;
      h *= 0xBF58476D1CE4E5B9ull;
      h ^= h >> 29;
    }
    return h;
  }

  template <class F>
  void forEach(F&& f) const {
    for (int k = 0; k < W; ++k) {
      uint64_t w = words[k];
      while (w) {
        const int b = __builtin_ctzll(w);
        f(k * 64 + b);
        w &= w - 1;
      }
    }
  }
};

// Cell masks of the 2D search map: up to 1024 cells (e.g. 32 x 32).
using CellMask = BitMask<16>;
// Voxel masks of the 3D pose map: up to 4096 voxels (e.g. 20 x 20 x 10).
using VoxelMask = BitMask<64>;

}  // namespace ape
