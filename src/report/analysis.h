#pragma once
/// One pass over a results database that every report, `certify`, `compare` and the baseline
/// share: per-episode digests (status, fall and the push it is attributed to, per-requirement
/// outcome) and per-requirement aggregates (k failures in n, worst margin and where it came
/// from, first-violation times, the one-sided Clopper-Pearson bound against the spec).
///
/// Conventions (docs/monitors.md §4–§6):
/// * A requirement fails in an episode when its verdict has passed = false. An episode with no
///   verdict for a requirement (a timeout, a crash before the monitor was built) counts as a
///   failure of it: certification must not gain from missing evidence. Such episodes are also
///   counted in `missing`.
/// * An episode survives when it did not fall and its status is "ok".
/// * A fall is attributed to the last push that started strictly before t_fall; a fall with no
///   earlier push is "unattributed". Pushes recorded in params are the pushes applied.
/// * Push direction is atan2(F_y, F_x) of the world-frame force, in degrees in [0, 360)
///   (0 = +x, forward for a robot walking along x; 90 = +y, left). Gait phase is the recorded
///   t_since_exchange / nominal step time.
/// * Impulse bins count *episodes*: an episode is in bin b when it received at least one push
///   with impulse in b, and fails in bin b when its fall is attributed to a push in b. Episodes
///   are independent, so each bin's Clopper-Pearson interval is exact.
#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/requirements.h"
#include "stats/sequential.h"
#include "stats/stats.h"
#include "store/store.h"
#include "store/stored_campaign.h"

namespace gaitproof {

/// What a requirement demands, from the manifest's resolved campaign or a --spec file.
using RequirementTarget = StoredRequirement;

/// The requirement set a report judges against.
struct RequirementTargets {
  double confidence{0.95};  ///< one-sided confidence of the certification bound
  std::vector<RequirementTarget> requirements;
  std::string origin;       ///< where it came from (manifest or spec file), for messages
};

/// Reads the JSON of a RequirementSet (store/stored_campaign.h DecodeRequirementSet). Throws
/// InputError naming `origin` on a malformed set.
RequirementTargets TargetsFromJson(const nlohmann::json& set, const std::string& origin);
/// From a loaded spec file (core/requirements.h).
RequirementTargets TargetsFromSet(const RequirementSet& set, const std::string& origin);

/// One applied push as the report reads it (the record's PushRecord, store/result.h, with its
/// direction).
struct AppliedPush {
  double t_s{0.0};
  double duration_s{0.0};
  std::array<double, 3> force_N{0.0, 0.0, 0.0};
  double impulse_Ns{0.0};
  double direction_deg{0.0};  ///< atan2(F_y, F_x) in [0, 360)
  double phase{0.0};          ///< t_since_exchange / nominal step time
  std::string support;        ///< "right" / "left"
};

/// Outcome of one requirement in one episode.
struct RequirementOutcome {
  bool present{false};        ///< the episode has a verdict for it
  bool failed{false};         ///< !passed, or no verdict
  double worst_margin{0.0};   ///< +inf when never sampled
  double t_worst_s{0.0};
  double char_scale{1.0};
  std::optional<double> first_violation_s;
  double violation_duration_s{0.0};  ///< time with a negative margin
};

struct EpisodeDigest {
  std::int64_t index{0};
  EpisodeStatus status{EpisodeStatus::kOk};
  bool fell{false};
  bool survived{false};
  std::optional<double> t_fall_s;
  std::string fall_reason;
  double sim_time_s{0.0};
  std::vector<AppliedPush> pushes;
  std::optional<std::size_t> fall_push;  ///< index into pushes of the push the fall is attributed to
  std::vector<RequirementOutcome> outcomes;  ///< parallel to CampaignAnalysis::requirements
};

struct RequirementSummary {
  RequirementTarget target;
  std::string unit;
  std::int64_t n{0};          ///< episodes judged
  std::int64_t k{0};          ///< failures (missing verdicts included)
  std::int64_t missing{0};    ///< episodes with no verdict for this requirement
  double worst_margin{0.0};   ///< min over episodes of the worst margin (+inf if none)
  std::optional<std::int64_t> worst_episode;  ///< lowest index attaining it
  double t_worst_s{0.0};
  std::vector<std::int64_t> failing_episodes;  ///< ascending
  std::optional<double> earliest_violation_s;
  std::optional<std::int64_t> earliest_violation_episode;
  std::optional<double> median_violation_s;
  std::int64_t n_violation_times{0};
  double upper_bound{1.0};    ///< one-sided Clopper-Pearson at the targets' confidence
  double lower_bound{0.0};    ///< one-sided Clopper-Pearson lower bound, same confidence
  /// p_U ≤ bound; nullopt when the bound is unknown.
  std::optional<bool> meets;
  /// meets (p_U ≤ bound), fails (p_L > bound: shown to exceed it) or inconclusive (neither);
  /// nullopt when the bound is unknown (docs/monitors.md §5.1).
  std::optional<stats::Decision> decision;
  /// The fewest failures in these n episodes that would show the bound exceeded; nullopt when
  /// the bound is unknown or no count would.
  std::optional<std::int64_t> failures_to_fail;
  /// Further failure-free episodes that would meet the bound (lower bound); nullopt when the
  /// bound is unknown or unreachable.
  std::optional<std::int64_t> still_needed;
};

struct CampaignAnalysis {
  std::string db_path;
  Manifest manifest;
  StoredCampaign campaign;      ///< the manifest's resolved campaign, decoded once
  std::string kind{"sampled"};  ///< the store's kind (store/store.h): sampled, or what chose the episodes
  double confidence{0.95};
  std::string requirements_origin;
  std::int64_t n{0};           ///< episodes in the database
  std::map<std::string, std::int64_t> status_counts;  ///< ok, solver_failure, timeout always present
  std::int64_t falls{0};
  std::int64_t survived{0};
  stats::ProbabilityInterval survival_interval;  ///< two-sided CP at `confidence`
  std::int64_t unattributed_falls{0};
  std::vector<RequirementSummary> requirements;
  std::vector<EpisodeDigest> episodes;  ///< ascending index
  /// The episode with the most negative normalised worst margin (min_r margin_r / scale_r),
  /// lowest index on ties; the first fallen episode when no margin is finite; nullopt if empty.
  std::optional<std::int64_t> worst_episode;

  const EpisodeDigest* Find(std::int64_t index) const;
};

/// Reads every episode of `store`. `targets` overrides the requirement set of the manifest;
/// a target id that no episode has a verdict for is an InputError (a spec for another campaign).
CampaignAnalysis Analyze(const ResultStore& store,
                         const std::optional<RequirementTargets>& targets = std::nullopt);

/// Opens `db_path` read-only and analyses it.
CampaignAnalysis AnalyzeDatabase(const std::string& db_path,
                                 const std::optional<RequirementTargets>& targets = std::nullopt);

/// Falls and the violations before them (docs/requirements.md §7): for each fallen episode, the
/// earliest first violation of any requirement strictly before t_fall (the requirement that
/// detects the fall is violated at t_fall, not before), and the lead time t_fall − that.
struct FallWarning {
  std::int64_t episode{0};
  double t_fall_s{0.0};
  std::optional<double> lead_s;     ///< absent: no requirement was violated before the fall
  std::string first_requirement;    ///< the requirement violated first
};
struct FallWarnings {
  std::vector<FallWarning> falls;   ///< ascending episode index
  std::int64_t warned{0};           ///< falls with a lead time
  /// Per requirement (parallel to CampaignAnalysis::requirements): falls it was violated before.
  std::vector<std::int64_t> warned_by;
  std::vector<double> median_lead_s;  ///< per requirement, over the falls it warned (NaN if none)
  double min_lead_s{0.0}, median_lead_s_all{0.0}, max_lead_s{0.0};  ///< over the warned falls
};
FallWarnings FallLeadTimes(const CampaignAnalysis& a);

/// Impulse bins: ascending edges e_0 < … < e_B in N·s; bin b is [e_b, e_{b+1}), the last bin
/// closed. Impulses beyond the last edge fall in the last bin, below the first in the first.
struct BinCount {
  double lo_Ns{0.0};
  double hi_Ns{0.0};
  std::int64_t n{0};  ///< episodes with at least one push in the bin
  std::int64_t k{0};  ///< of them, falls attributed to a push in the bin
  std::vector<std::int64_t> failing_episodes;
  stats::ProbabilityInterval survival_interval;  ///< two-sided CP on (n − k)/n
};
/// Edges [0, nice(J_max)] split into `bins` equal bins (empty when no push was applied).
std::vector<double> ChooseImpulseEdges(const CampaignAnalysis& a, int bins = 8);
std::size_t BinOf(const std::vector<double>& edges, double impulse_Ns);
std::vector<BinCount> CountImpulseBins(const CampaignAnalysis& a, const std::vector<double>& edges);

/// The protocol of a campaign: everything that must agree for two runs to be compared episode
/// by episode. From the resolved config: plant, plant_options, gait (command schedule),
/// duration_s, faults, seed, the physical robot (robot minus `limits` and `name`) and each
/// requirement's id, monitor and monitor parameters (not its bound or description). The
/// controller and robot.limits are deliberately left out: they are what a comparison varies.
nlohmann::json ProtocolOf(const StoredCampaign& campaign);
/// The same, of a resolved campaign's JSON.
nlohmann::json ProtocolOf(const nlohmann::json& config);
/// SHA-256 of the canonical JSON of the protocol.
std::string ProtocolHash(const nlohmann::json& protocol);
/// Leaf-level differences "path: <a> vs <b>" between two JSON values, at most `limit` lines.
std::vector<std::string> DiffJson(const nlohmann::json& a, const nlohmann::json& b,
                                  std::size_t limit = 20);

}  // namespace gaitproof
