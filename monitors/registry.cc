#include "monitors/registry.h"

#include <array>

#include "core/error.h"
#include "monitors/capture_point_bounded.h"
#include "monitors/fall.h"
#include "monitors/solver_health.h"
#include "monitors/zmp_in_support_polygon.h"

namespace gaitproof {
namespace {

using Factory = std::unique_ptr<Monitor> (*)(const Requirement&, const RobotSpec&);

template <class M>
std::unique_ptr<Monitor> Make(const Requirement& r, const RobotSpec& s) {
  return std::make_unique<M>(r, s);
}

struct Registration {
  const char* kind;
  Factory make;
};

constexpr std::array<Registration, 4> kRegistry{{
    {"zmp_in_support_polygon", &Make<ZmpInSupportPolygonMonitor>},
    {"capture_point_bounded", &Make<CapturePointBoundedMonitor>},
    {"fall", &Make<FallMonitor>},
    {"solver_health", &Make<SolverHealthMonitor>},
}};

}  // namespace

std::unique_ptr<Monitor> MakeMonitor(const Requirement& requirement, const RobotSpec& spec) {
  for (const Registration& r : kRegistry)
    if (requirement.monitor == r.kind) return r.make(requirement, spec);
  std::string known;
  for (const Registration& r : kRegistry) known += std::string(known.empty() ? "" : ", ") + r.kind;
  throw InputError("requirement '" + requirement.id + "': key 'monitor': unknown monitor kind '" +
                   requirement.monitor + "', expected one of: " + known);
}

std::vector<std::unique_ptr<Monitor>> MakeMonitors(const RequirementSet& set, const RobotSpec& spec) {
  std::vector<std::unique_ptr<Monitor>> monitors;
  monitors.reserve(set.requirements.size());
  for (const Requirement& r : set.requirements) monitors.push_back(MakeMonitor(r, spec));
  return monitors;
}

std::vector<std::string> MonitorKinds() {
  std::vector<std::string> kinds;
  for (const Registration& r : kRegistry) kinds.emplace_back(r.kind);
  return kinds;
}

}  // namespace gaitproof
