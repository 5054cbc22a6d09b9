#include "engine/fault_signal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/error.h"

namespace gaitproof {

const std::vector<std::string>& FaultSignal::Types() {
  static const std::vector<std::string> kTypes = {"off",   "dropout", "stuck",        "bias",      "scale",
                                                  "noise", "delay",   "intermittent", "non_finite"};
  return kTypes;
}

std::size_t FaultSignal::ParameterCount(const std::string& type, std::size_t dimension) {
  if (type == "bias" || type == "scale" || type == "noise") return dimension;
  if (type == "delay") return 1;
  if (type == "intermittent") return 2;
  return 0;
}

void FaultSignal::Check(const ChannelFault& f, std::size_t dimension) {
  const auto& types = Types();
  if (std::find(types.begin(), types.end(), f.type) == types.end())
    throw InputError("channel '" + f.channel + "' takes no fault type '" + f.type + "'");
  const std::size_t want = ParameterCount(f.type, dimension);
  if (f.value.size() != want)
    throw InputError("channel '" + f.channel + "': fault type '" + f.type + "' takes " +
                     std::to_string(want) + " values, got " + std::to_string(f.value.size()));
  for (double v : f.value)
    if (!std::isfinite(v)) throw InputError("channel '" + f.channel + "': non-finite fault parameter");
  if (f.type == "noise")
    for (double v : f.value)
      if (v < 0) throw InputError("channel '" + f.channel + "': noise std must be >= 0");
  if (f.type == "delay" && f.value[0] < 0)
    throw InputError("channel '" + f.channel + "': delay must be >= 0 s");
  if (f.type == "intermittent" && (!(f.value[0] > 0) || f.value[1] < 0 || f.value[1] > 1))
    throw InputError("channel '" + f.channel + "': intermittent takes a period > 0 s and a duty in [0, 1]");
}

FaultSignal::FaultSignal(ChannelFault fault, std::size_t dimension, std::size_t fault_index,
                         RandomStream noise)
    : fault_(std::move(fault)), n_(dimension), noise_(std::move(noise)),
      clean_(dimension), last_clean_(dimension), last_out_(dimension), stuck_(dimension) {
  Check(fault_, n_);
  if (fault_.type == "dropout") fault_.type = "off";
  const std::string& t = fault_.type;
  kind_ = t == "off" ? Kind::kOff : t == "stuck" ? Kind::kStuck : t == "bias" ? Kind::kBias
        : t == "scale" ? Kind::kScale : t == "noise" ? Kind::kNoise : t == "delay" ? Kind::kDelay
        : t == "intermittent" ? Kind::kIntermittent : Kind::kNonFinite;
  evidence_.fault_index = fault_index;
  if (kind_ == Kind::kDelay) {
    ring_t_.resize(16);
    ring_x_.resize(16 * n_);
  }
}

void FaultSignal::Remember(double t_s, const double* x) {
  const std::size_t cap = ring_t_.size();
  if (count_ == cap) {  // grow: unroll the ring into twice the room (amortised, bounded by d/Δt)
    std::vector<double> t2(2 * cap), x2(2 * cap * n_);
    for (std::size_t k = 0; k < count_; ++k) {
      const std::size_t j = (head_ + k) % cap;
      t2[k] = ring_t_[j];
      std::copy_n(&ring_x_[j * n_], n_, &x2[k * n_]);
    }
    ring_t_ = std::move(t2);
    ring_x_ = std::move(x2);
    head_ = 0;
  }
  const std::size_t j = (head_ + count_) % ring_t_.size();
  ring_t_[j] = t_s;
  std::copy_n(x, n_, &ring_x_[j * n_]);
  ++count_;
  // Keep one sample at or before t − d and everything newer.
  const double horizon = t_s - fault_.value[0];
  while (count_ >= 2 && ring_t_[(head_ + 1) % ring_t_.size()] <= horizon + 1e-12) {
    head_ = (head_ + 1) % ring_t_.size();
    --count_;
  }
}

const double* FaultSignal::Delayed(double t_s) const {
  const double horizon = t_s - fault_.value[0] + 1e-12;
  // Newest sample not newer than the horizon; the oldest while the line is still filling.
  std::size_t best = head_;
  for (std::size_t k = 0; k < count_; ++k) {
    const std::size_t j = (head_ + k) % ring_t_.size();
    if (ring_t_[j] <= horizon) best = j; else break;
  }
  return &ring_x_[best * n_];
}

void FaultSignal::Apply(double t_s, double* x, bool gate) {
  std::copy_n(x, n_, clean_.data());
  if (kind_ == Kind::kDelay) Remember(t_s, x);
  const bool open = gate && t_s >= fault_.t_start_s && t_s < fault_.t_end_s;
  if (open && !t_open_s_) {
    t_open_s_ = t_s;
    // "Stuck at the last value": the last sample before the fault, or this one if none.
    std::copy_n(have_last_ ? last_clean_.data() : clean_.data(), n_, stuck_.data());
  }
  active_ = open;
  if (open) {
    const auto& v = fault_.value;
    switch (kind_) {
      case Kind::kOff:
        std::fill_n(x, n_, 0.0);
        break;
      case Kind::kStuck:
        std::copy_n(stuck_.data(), n_, x);
        break;
      case Kind::kBias:
        for (std::size_t i = 0; i < n_; ++i) x[i] += v[i];
        break;
      case Kind::kScale:
        for (std::size_t i = 0; i < n_; ++i) x[i] *= v[i];
        break;
      case Kind::kNoise:
        for (std::size_t i = 0; i < n_; ++i) x[i] += v[i] * noise_.Normal();
        break;
      case Kind::kDelay:
        std::copy_n(Delayed(t_s), n_, x);
        break;
      case Kind::kIntermittent: {
        const double phase = std::fmod(t_s - *t_open_s_, v[0]);
        if (phase < v[1] * v[0] && have_last_) std::copy_n(last_out_.data(), n_, x);
        break;
      }
      case Kind::kNonFinite:
        std::fill_n(x, n_, std::numeric_limits<double>::quiet_NaN());
        break;
    }
    double effect = 0.0;
    for (std::size_t i = 0; i < n_; ++i) {
      const double d = std::abs(x[i] - clean_[i]);
      if (std::isnan(d)) {
        if (!std::isnan(clean_[i])) effect = std::numeric_limits<double>::infinity();
      } else {
        effect = std::max(effect, d);
      }
    }
    if (effect > 0.0) {
      if (!evidence_.t_active_s) evidence_.t_active_s = t_s;
      evidence_.max_abs_effect = std::max(evidence_.max_abs_effect, effect);
    }
  }
  std::copy_n(clean_.data(), n_, last_clean_.data());
  std::copy_n(x, n_, last_out_.data());
  have_last_ = true;
}

}  // namespace gaitproof
