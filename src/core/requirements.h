#pragma once
/// Requirement sets (spec/requirements/*.yaml): what "correct" means, as data. Each
/// requirement ties a monitor kind to an id, its parameters and the failure probability a
/// certification run must bound at the set's one-sided confidence.
#include <map>
#include <string>
#include <vector>

#include "core/config.h"

namespace gaitproof {

struct Requirement {
  std::string id;                       ///< e.g. "ZMP-01"
  std::string monitor;                  ///< monitor kind (the monitor registry's, monitors/registry.h); "stl" for a formula
  std::string stl;                      ///< a formula (stl/stl.h, docs/requirements.md) instead of a monitor kind
  double char_scale{1.0};               ///< a formula's characteristic scale, in its unit (normalised margins only)
  double safety_margin_m{0.0};          ///< δ_safe subtracted from a distance margin
  double max_failure_probability{0.01}; ///< bound `certify` checks the Clopper-Pearson bound against
  std::string description;

  // Monitor parameters (docs/monitors.md §2, §3). Each monitor reads only the fields of its kind;
  // the defaults are the docs/monitors.md recommendations for GTX-III.
  int capture_steps{8};                 ///< N of the N-step box capture region (8 stands for ∞, §2.3)
  double fall_tilt_max_rad{0.785398};   ///< θ_fall: tilt above this is a fall (45°, §3.2)
  double fall_com_height_fraction{0.6}; ///< COM height below this fraction of z0 is a fall (§3.2)
  double flight_time_max_s{0.05};       ///< t_flight: support lost for longer than this is a fall (§1.3)
  int non_foot_contact_min_samples{2};  ///< debounce: consecutive samples of non-foot contact (§3.3)
  double non_foot_contact_min_duration_s{0.005};  ///< debounce: and at least this long (§3.3)

  template <class A>
  void Visit(A& a) {
    a.Required("id", id);
    if constexpr (A::kLoading) {
      // Either a registered monitor kind (monitors/registry.h CheckMonitorKinds) or a formula.
      a.Field("monitor", monitor);
      a.Field("stl", stl);
      if (stl.empty() && monitor.empty())
        a.node().Fail("missing required key 'monitor' (a monitor kind) or 'stl' (a formula)");
      if (!stl.empty() && monitor.empty()) monitor = "stl";
      if (!stl.empty() && monitor != "stl")
        a.node().Child("stl").Fail("expected either 'monitor' or 'stl' in one requirement, got both");
      if (a.Seen("stl") && a.node().node()["stl"] && stl.empty()) a.node().Child("stl").Fail("expected a non-empty formula");
      if (monitor == "stl" && stl.empty()) a.node().Child("monitor").Fail("expected a monitor kind; a formula is given as 'stl: ...'");
    } else {
      a.Required("monitor", monitor);
      if (!stl.empty()) a.Field("stl", stl);
    }
    if constexpr (A::kLoading) {
      if (!stl.empty()) a.Field("char_scale", char_scale, Range::Positive());
    } else if (!stl.empty()) {
      a.Field("char_scale", char_scale);
    }
    a.Field("safety_margin_m", safety_margin_m, Range::NonNegative());
    a.Field("max_failure_probability", max_failure_probability, Range::Closed(0.0, 1.0));
    a.Field("description", description);
    a.Field("capture_steps", capture_steps, Range::Closed(0.0, 64.0));
    a.Field("fall_tilt_max_rad", fall_tilt_max_rad, Range::Open(0.0, 3.141592653589793));
    a.Field("fall_com_height_fraction", fall_com_height_fraction, Range::Open(0.0, 1.0));
    a.Field("flight_time_max_s", flight_time_max_s, Range::Positive());
    a.Field("non_foot_contact_min_samples", non_foot_contact_min_samples, Range::AtLeast(1.0));
    a.Field("non_foot_contact_min_duration_s", non_foot_contact_min_duration_s, Range::NonNegative());
  }
};

/// Named constants a formula may use in place of a number (`constants: {zmp_tol_s: 0.1}`).
struct NamedConstants {
  std::map<std::string, double> values;
  void Load(const ConfigNode& n);
  nlohmann::json ToJson() const;
};

struct RequirementSet {
  double confidence{0.95};              ///< one-sided confidence of certification bounds
  NamedConstants constants;             ///< for formulas; written only when there are some
  std::vector<Requirement> requirements;

  template <class A>
  void Visit(A& a) {
    a.Field("confidence", confidence, Range::Open(0.0, 1.0));
    if constexpr (A::kLoading) {
      a.Field("constants", constants);
    } else if (!constants.values.empty()) {
      a.Field("constants", constants);
    }
    a.Required("requirements", requirements);
  }
  /// Checks ids are unique and the set is not empty; throws InputError naming `origin`.
  void Validate(const std::string& origin) const;
};

RequirementSet LoadRequirementSet(const std::string& file);

}  // namespace gaitproof
