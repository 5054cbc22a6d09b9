#include "monitors/stl_signals.h"

#include <algorithm>
#include <limits>

#include "core/error.h"
#include "monitors/registry.h"

namespace gaitproof {
namespace {

// The Truth quantities, in column order; the monitors' margins follow.
enum Quantity : int {
  kTime, kComX, kComY, kComVx, kComVy, kComHeight, kCpX, kCpY, kZmpX, kZmpY, kTilt, kSinceExchange,
  kSupport, kPushActive, kSteps, kQuantities
};

double QuantityOf(int q, const Truth& truth) {
  switch (q) {
    case kTime: return truth.t_s;
    case kComX: return truth.com_W.x();
    case kComY: return truth.com_W.y();
    case kComVx: return truth.com_vel_W.x();
    case kComVy: return truth.com_vel_W.y();
    case kComHeight: return truth.com_height_m;
    case kCpX: return truth.CapturePointW().x();
    case kCpY: return truth.CapturePointW().y();
    case kZmpX: return truth.zmp_valid ? truth.zmp_W.x() : std::numeric_limits<double>::quiet_NaN();
    case kZmpY: return truth.zmp_valid ? truth.zmp_W.y() : std::numeric_limits<double>::quiet_NaN();
    case kTilt: return truth.tilt_rad;
    case kSinceExchange: return truth.t_since_exchange_s;
    case kSupport: return Lambda(truth.support);
    case kPushActive: return truth.push_active ? 1.0 : 0.0;
    default: return static_cast<double>(truth.step_count);  // kSteps
  }
}

}  // namespace

const std::vector<stl::Signal>& StlSignals() {
  static const std::vector<stl::Signal> signals = [] {
    std::vector<stl::Signal> s = {
        {"time_s", "s"},        {"com_x_m", "m"},      {"com_y_m", "m"},   {"com_vx_mps", "m/s"},
        {"com_vy_mps", "m/s"},  {"com_height_m", "m"}, {"cp_x_m", "m"},    {"cp_y_m", "m"},
        {"zmp_x_m", "m"},       {"zmp_y_m", "m"},      {"tilt_rad", "rad"}, {"t_since_exchange_s", "s"},
        {"support", "flag"},    {"push_active", "flag"},  {"steps", "1"}};
    for (const auto& e : MonitorEntries())
      if (!e.signal.empty()) s.push_back({e.signal, e.unit});
    return s;
  }();
  return signals;
}

int MarginSignalIndex(const std::string& kind) {
  int index = kQuantities;
  for (const auto& e : MonitorEntries()) {
    if (e.signal.empty()) continue;
    if (e.kind == kind) return index;
    ++index;
  }
  return -1;
}

StlSignalSampler::StlSignalSampler(const RobotSpec& spec, const std::vector<int>& used,
                                   const std::vector<std::pair<int, const Monitor*>>& provided)
    : spec_(&spec), used_(used), values_(StlSignals().size(), std::numeric_limits<double>::quiet_NaN()),
      provided_(provided) {
  for (int q = 0; q < kQuantities; ++q) {
    if (!used.empty() && std::find(used.begin(), used.end(), q) == used.end()) continue;
    switch (q) {
      case kTime: doubles_.emplace_back(q, &Truth::t_s); break;
      case kComHeight: doubles_.emplace_back(q, &Truth::com_height_m); break;
      case kTilt: doubles_.emplace_back(q, &Truth::tilt_rad); break;
      case kSinceExchange: doubles_.emplace_back(q, &Truth::t_since_exchange_s); break;
      case kPushActive: flags_.emplace_back(q, &Truth::push_active); break;
      default: quantities_.push_back(q);
    }
  }
  MakeMargins();
  ResolveProvided();
}

void StlSignalSampler::ResolveProvided() {
  provided_sources_.clear();
  provided_calls_.clear();
  for (const auto& [index, monitor] : provided_) {
    if (!monitor) continue;  // a placeholder until Restart names the monitor
    if (const double* source = monitor->LastUnshiftedMarginSource()) {
      provided_sources_.emplace_back(index, source);
    } else {
      provided_calls_.emplace_back(index, monitor);
    }
  }
}

void StlSignalSampler::MakeMargins() {
  margins_.clear();
  observe_rest_ = !quantities_.empty();
  int index = kQuantities;
  for (const auto& e : MonitorEntries()) {
    if (e.signal.empty()) continue;
    bool given = false;
    for (const auto& p : provided_) given = given || p.first == index;
    if (!given && (used_.empty() || std::find(used_.begin(), used_.end(), index) != used_.end())) {
      Requirement r;  // the kind's defaults, no safety margin
      r.id = e.signal;
      r.monitor = e.kind;
      margins_.emplace_back(index, e.make(r, *spec_));
      observe_rest_ = true;
    }
    ++index;
  }
}

void StlSignalSampler::Restart(const std::vector<std::pair<int, const Monitor*>>& provided) {
  GP_CHECK(provided.size() == provided_.size(), "StlSignalSampler::Restart: other provided signals");
  for (std::size_t k = 0; k < provided.size(); ++k) {
    GP_CHECK(provided[k].first == provided_[k].first, "StlSignalSampler::Restart: other provided signals");
    provided_[k].second = provided[k].second;
  }
  ResolveProvided();
  std::fill(values_.begin(), values_.end(), std::numeric_limits<double>::quiet_NaN());
  // The margins' own monitors start afresh (a monitor kind has no reset).
  if (!margins_.empty()) MakeMargins();
}

StlSignalSampler::~StlSignalSampler() = default;

void StlSignalSampler::ObserveRest(const Truth& truth, const StepCommand& command, double dt_s) {
  double* v = values_.data();
  for (int q : quantities_) v[q] = QuantityOf(q, truth);
  for (auto& [index, monitor] : margins_) {
    monitor->Observe(truth, command, dt_s);
    v[index] = monitor->LastMargin();
  }
}

}  // namespace gaitproof
