#include "monitors/stl_signals.h"

#include <algorithm>
#include <limits>

#include "monitors/registry.h"

namespace gaitproof {
namespace {

// The Truth quantities, in column order; the monitors' margins follow.
enum Quantity : int {
  kTime, kComX, kComY, kComVx, kComVy, kComHeight, kCpX, kCpY, kZmpX, kZmpY, kTilt, kSinceExchange,
  kSupport, kPushActive, kSteps, kQuantities
};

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
    : values_(StlSignals().size(), std::numeric_limits<double>::quiet_NaN()), provided_(provided) {
  int index = kQuantities;
  for (const auto& e : MonitorEntries()) {
    if (e.signal.empty()) continue;
    bool given = false;
    for (const auto& p : provided) given = given || p.first == index;
    if (!given && (used.empty() || std::find(used.begin(), used.end(), index) != used.end())) {
      Requirement r;  // the kind's defaults, no safety margin
      r.id = e.signal;
      r.monitor = e.kind;
      margins_.emplace_back(index, e.make(r, spec));
    }
    ++index;
  }
}

StlSignalSampler::~StlSignalSampler() = default;

void StlSignalSampler::Observe(const Truth& truth, const StepCommand& command, double dt_s) {
  double* v = values_.data();
  const Vec2 cp = truth.CapturePointW();
  v[kTime] = truth.t_s;
  v[kComX] = truth.com_W.x();
  v[kComY] = truth.com_W.y();
  v[kComVx] = truth.com_vel_W.x();
  v[kComVy] = truth.com_vel_W.y();
  v[kComHeight] = truth.com_height_m;
  v[kCpX] = cp.x();
  v[kCpY] = cp.y();
  v[kZmpX] = truth.zmp_valid ? truth.zmp_W.x() : std::numeric_limits<double>::quiet_NaN();
  v[kZmpY] = truth.zmp_valid ? truth.zmp_W.y() : std::numeric_limits<double>::quiet_NaN();
  v[kTilt] = truth.tilt_rad;
  v[kSinceExchange] = truth.t_since_exchange_s;
  v[kSupport] = Lambda(truth.support);
  v[kPushActive] = truth.push_active ? 1.0 : 0.0;
  v[kSteps] = static_cast<double>(truth.step_count);
  for (auto& [index, monitor] : margins_) {
    monitor->Observe(truth, command, dt_s);
    v[index] = monitor->LastMargin();
  }
  for (const auto& [index, monitor] : provided_) v[index] = monitor->LastMargin();
}

}  // namespace gaitproof
