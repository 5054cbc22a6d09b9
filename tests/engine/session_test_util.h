#pragma once
// Helpers for the scenario-session tests: the smoke campaign and a scenario of one push.
#include <string>

#include "engine/session.h"

namespace gaitproof::testing {

inline std::string SmokeCampaign() { return std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml"; }

/// The session's empty scenario with one rectangular 0.05 s push of `fy` N along y at `phase`
/// of the trigger's step.
inline Scenario OnePush(const ScenarioSession& s, double fy, double phase) {
  Scenario sc = s.EmptyScenario();
  PushOccurrence o;
  o.values = {Vec3(0.0, fy, 0.0), 0.05, "rect"};
  o.start.kind = PushStart::Kind::kPhase;
  o.start.phase = phase;
  sc.faults[0].pushes = {o};
  return sc;
}

}  // namespace gaitproof::testing
