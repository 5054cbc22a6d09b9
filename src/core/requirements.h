#pragma once
/// Requirement sets (spec/requirements/*.yaml): what "correct" means, as data. Each
/// requirement ties a monitor kind to an id, its parameters and the failure probability a
/// certification run must bound at the set's one-sided confidence.
#include <string>
#include <vector>

#include "core/config.h"

namespace gaitproof {

struct Requirement {
  std::string id;                       ///< e.g. "ZMP-01"
  std::string monitor;                  ///< monitor kind, e.g. "zmp_in_support_polygon"
  double safety_margin_m{0.0};          ///< δ_safe subtracted from a distance margin
  double max_failure_probability{0.01}; ///< bound `certify` checks the Clopper-Pearson bound against
  std::string description;

  template <class A>
  void Visit(A& a) {
    a.Required("id", id);
    a.Choice("monitor", monitor,
             {"zmp_in_support_polygon", "capture_point_bounded", "fall", "solver_health"}, true);
    a.Field("safety_margin_m", safety_margin_m, Range::NonNegative());
    a.Field("max_failure_probability", max_failure_probability, Range::Closed(0.0, 1.0));
    a.Field("description", description);
  }
};

struct RequirementSet {
  double confidence{0.95};              ///< one-sided confidence of certification bounds
  std::vector<Requirement> requirements;

  template <class A>
  void Visit(A& a) {
    a.Field("confidence", confidence, Range::Open(0.0, 1.0));
    a.Required("requirements", requirements);
  }
  /// Checks ids are unique and the set is not empty; throws InputError naming `origin`.
  void Validate(const std::string& origin) const;
};

RequirementSet LoadRequirementSet(const std::string& file);

}  // namespace gaitproof
