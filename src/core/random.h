#pragma once
/// Counter-based random streams (Random123 Philox4x64-10).
///
/// Every random draw of an episode comes from a stream keyed by (campaign seed, episode index,
/// purpose). The purpose is a string ("fault/0/force", "plant/imu") hashed to 64 bits. The
/// n-th draw of a stream is a pure function of (seed, episode, purpose, n), so an episode is a
/// pure function of its index whatever the thread count, process count or order of execution.
#include <cstdint>
#include <string_view>

namespace gaitproof {

/// 64-bit FNV-1a hash (stable across platforms and builds).
std::uint64_t Fnv1a64(std::string_view s);

class RandomStream {
 public:
  RandomStream() = default;
  RandomStream(std::uint64_t seed, std::uint64_t episode, std::string_view purpose);

  /// A sub-stream with a derived purpose "<purpose>/<name>"; independent of this stream.
  RandomStream Derive(std::string_view name) const;

  /// Uniform in [0, 1) with 53 random bits.
  double Uniform01();
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi);
  /// Standard normal (Box-Muller on two uniforms).
  double Normal();
  /// Uniform integer in [0, n), n > 0.
  std::uint64_t UniformIndex(std::uint64_t n);
  /// Raw 64-bit output.
  std::uint64_t Next64();

  std::uint64_t seed() const { return seed_; }
  std::uint64_t episode() const { return episode_; }
  std::uint64_t purpose_hash() const { return purpose_; }
  std::uint64_t draws() const { return counter_; }

 private:
  std::uint64_t seed_{0};
  std::uint64_t episode_{0};
  std::uint64_t purpose_{0};
  std::uint64_t counter_{0};    // index of the next 4x64 block
  std::uint64_t block_[4]{};
  int used_{4};                 // outputs of block_ already consumed
};

}  // namespace gaitproof
