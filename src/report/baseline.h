#pragma once
/// Baselines for `compare`: the counts of a run reduced to what a regression check needs, either
/// read from a results database or from a baseline JSON written by `report --baseline FILE`
/// (committed under reports/baselines/).
///
/// Baseline JSON ("format": "gaitproof-baseline-1"):
///   campaign, database, config_hash, code_version, created_utc, controller, robot_limits,
///   protocol {…}, protocol_hash (SHA-256 of the canonical protocol JSON),
///   confidence, episodes {n, indices: [[first, last], …] (inclusive runs), falls, survived, status},
///   requirements [{id, monitor, unit, k, n, missing, worst_margin (null = none),
///                  worst_episode, failing_episodes [...]}],
///   impulse_bins {edges_Ns [...], bins [{lo_Ns, hi_Ns, n, k, failing_episodes [...]}]}
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "report/analysis.h"

namespace gaitproof {

/// One side of a comparison.
struct RunSide {
  std::string source;          ///< the file it was read from
  bool from_database{false};
  std::string campaign;
  std::string config_hash;
  std::string code_version;
  nlohmann::json controller;   ///< config.controller (informational: allowed to differ)
  nlohmann::json robot_limits; ///< config.robot.limits (informational: allowed to differ)
  nlohmann::json protocol;
  std::string protocol_hash;
  double confidence{0.95};
  std::vector<std::int64_t> indices;  ///< ascending episode indices present
  std::int64_t falls{0};
  std::int64_t survived{0};
  struct Requirement {
    std::string id;
    std::string monitor;
    std::string unit;
    std::int64_t k{0};
    std::int64_t n{0};
    std::int64_t missing{0};
    std::optional<double> worst_margin;
    std::optional<std::int64_t> worst_episode;
    std::vector<std::int64_t> failing_episodes;  ///< ascending
    /// Per episode, parallel to RunSide::indices: the verdict's worst margin and the fraction
    /// of the episode's simulated time spent in violation (time in violation / sim_time_s, so
    /// that an episode cut short by a fall is not counted as better), NaN where the episode has
    /// no verdict or no finite value. Empty when a baseline file predates them.
    std::vector<double> episode_worst_margin;
    std::vector<double> episode_violation_fraction;
  };
  std::vector<Requirement> requirements;
  std::vector<double> edges_Ns;
  std::vector<BinCount> bins;
};

nlohmann::json BaselineJson(const CampaignAnalysis& a);
/// The side of an analysed database; its impulse bins use ChooseImpulseEdges(a).
RunSide SideFromAnalysis(const CampaignAnalysis& a);
/// Reads a baseline JSON; InputError naming the file and the key on malformed input or a
/// protocol that does not hash to its protocol_hash.
RunSide LoadBaselineJson(const std::string& file);

/// Inclusive runs [[first, last], …] of ascending indices, and back.
nlohmann::json IndexRuns(const std::vector<std::int64_t>& ascending);

}  // namespace gaitproof
