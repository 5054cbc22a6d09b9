#include "core/random.h"

#include <Random123/philox.h>

#include <cmath>
#include <string>

namespace gaitproof {

std::uint64_t Fnv1a64(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

RandomStream::RandomStream(std::uint64_t seed, std::uint64_t episode, std::string_view purpose)
    : seed_(seed), episode_(episode), purpose_(Fnv1a64(purpose)) {}

RandomStream RandomStream::Derive(std::string_view name) const {
  RandomStream r = *this;
  // Chain the hash so that "a/b" derived from "a" differs from any other composition.
  std::string key = std::to_string(purpose_);
  key += '/';
  key.append(name.data(), name.size());
  r.purpose_ = Fnv1a64(key);
  r.counter_ = 0;
  r.used_ = 4;
  return r;
}

std::uint64_t RandomStream::Next64() {
  if (used_ == 4) {
    r123::Philox4x64 gen;
    r123::Philox4x64::key_type key = {{seed_, episode_}};
    r123::Philox4x64::ctr_type ctr = {{counter_, purpose_, 0x67616974ULL, 0x70726f6fULL}};
    const auto out = gen(ctr, key);
    for (int i = 0; i < 4; ++i) block_[i] = out.v[i];
    ++counter_;
    used_ = 0;
  }
  return block_[used_++];
}

double RandomStream::Uniform01() {
  return static_cast<double>(Next64() >> 11) * 0x1.0p-53;
}

double RandomStream::Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }

double RandomStream::Normal() {
  // 1 - U is in (0, 1], so the log is finite.
  const double u1 = 1.0 - Uniform01();
  const double u2 = Uniform01();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

std::uint64_t RandomStream::UniformIndex(std::uint64_t n) {
  // Rejection sampling for an unbiased index.
  const std::uint64_t limit = (~std::uint64_t{0}) - (~std::uint64_t{0}) % n;
  std::uint64_t x;
  do {
    x = Next64();
  } while (x >= limit);
  return x % n;
}

}  // namespace gaitproof
