#pragma once
/// What a reader of a results database (src/report) needs from the manifest's resolved
/// campaign (`config_json`, store/store.h), decoded once into one typed struct: the one place
/// that reads the stored configuration's JSON. The engine loads the same JSON as a whole
/// Campaign (engine/campaign.h LoadResolvedCampaign); the report, which runs nothing, reads
/// only this.
///
/// Sections a reader shows or fingerprints but does not interpret (the controller's options,
/// the fault box, the robot's limits, the protocol) stay JSON, as configured: their shapes
/// belong to the controller, the fault catalogue and the robot spec.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/robot_spec.h"

namespace gaitproof {

/// One requirement of a stored requirement set (or of a --spec file).
struct StoredRequirement {
  std::string id;
  std::string monitor;  ///< "" when the set does not name it
  /// The bound certify checks against; nullopt when the set gives none.
  std::optional<double> max_failure_probability;
  /// The requirement's full JSON (monitor parameters included), for the protocol fingerprint.
  nlohmann::json definition = nlohmann::json::object();
};

struct StoredRequirementSet {
  double confidence{0.95};  ///< one-sided confidence of the certification bound
  std::vector<StoredRequirement> requirements;
};

/// Reads {"confidence", "requirements": [{id, monitor, max_failure_probability, ...}]} (the JSON
/// of a RequirementSet, core/requirements.h). Unknown keys are kept in `definition` and
/// otherwise ignored. Throws InputError naming `origin` and the key on a malformed set.
StoredRequirementSet DecodeRequirementSet(const nlohmann::json& set, const std::string& origin);

/// One axis of a stored sweep (engine/sweep.h).
struct StoredSweepAxis {
  std::string name;
  std::vector<std::string> paths;
  std::vector<double> values;
  bool scale{false};
  /// The campaign's own value of the axis (its first path in the resolved campaign; 1 for a
  /// scale axis); nullopt when that is not a number.
  std::optional<double> own_value;
};

struct StoredCampaign {
  std::string description;      ///< "" when absent
  std::string plant;            ///< "" when absent
  std::string controller_kind;  ///< controller.kind (or the controller when it is a name); "" when absent
  nlohmann::json controller;    ///< the controller section as configured; null when absent
  nlohmann::json duration_s;    ///< as stored; null when absent
  nlohmann::json faults;        ///< the fault box as configured; null when absent
  nlohmann::json robot_limits;  ///< robot.limits as configured (shown and compared); null when absent
  /// robot.limits read as the robot spec reads it; nullopt when absent or when it does not load.
  std::optional<LimitsSpec> limits;
  /// robot.foot read as the robot spec reads it (its defaults for absent keys; all defaults when
  /// it does not load).
  FootSpec foot;
  /// The resolved requirement set; nullopt when the manifest holds none (older databases).
  std::optional<StoredRequirementSet> requirements;
  /// The sweep's axes (empty: not a sweep) and its episodes per point (the campaign's
  /// `episodes`; 0 when absent).
  std::vector<StoredSweepAxis> sweep;
  std::int64_t episodes{0};
  /// The scenario-defining sections, null when absent: plant, plant_options, gait, duration_s,
  /// faults (a push's length under its first name, `duration_s`, as baselines written before
  /// it became `pulse_s` have it), seed, robot (without `limits` and `name`) and requirements
  /// (each without its bound and description). Which plant-owned sections belong to the
  /// protocol the plant registry says (report/analysis.h ProtocolOf).
  nlohmann::json protocol = nlohmann::json::object();
  /// Every top-level section of the configuration by key (a plant's options live under the
  /// plant's own key).
  std::map<std::string, nlohmann::json> sections;
};

/// Decodes the manifest's resolved campaign. A configuration that is not a map decodes as one
/// with every section absent. Throws InputError naming `origin` and the key on a malformed
/// requirement set or sweep.
StoredCampaign DecodeStoredCampaign(const nlohmann::json& config, const std::string& origin);

}  // namespace gaitproof
