#pragma once
/// Campaign files (campaigns/*.yaml): plant, robot spec, controller, gait command schedule,
/// fault distributions, requirement set, episode count and seed. Loaded strictly and validated
/// once; its fully resolved form (robot spec and requirement set inlined, defaults included)
/// is what the results manifest stores and hashes, and what `replay` runs again.
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "control/controller.h"
#include "core/config.h"
#include "core/random.h"
#include "core/requirements.h"
#include "core/robot_spec.h"
#include "plants/lipm/lipm_plant.h"

namespace gaitproof {

/// A scalar distribution written in a campaign file:
///   3.0                                   fixed value
///   {fixed: 3.0}
///   {uniform: [lo, hi]}
///   {normal: {mean: m, std: s, min: a, max: b}}   (truncated to [a, b] by resampling)
///   {choice: [v1, v2, ...]}
struct Distribution {
  std::string kind{"fixed"};
  double a{0.0};     ///< fixed value, uniform lo, normal mean
  double b{0.0};     ///< uniform hi, normal std
  double lo{-std::numeric_limits<double>::infinity()};  ///< normal truncation
  double hi{std::numeric_limits<double>::infinity()};
  std::vector<double> choices;

  static Distribution Fixed(double v) { Distribution d; d.a = v; return d; }
  double Sample(RandomStream& rng) const;
  /// The smallest and largest values the distribution can produce.
  double Min() const;
  double Max() const;
  void Load(const ConfigNode& n);
  nlohmann::json ToJson() const;
};

struct Vec3Distribution {
  Distribution x, y, z;
  template <class A>
  void Visit(A& a) {
    a.Field("x", x);
    a.Field("y", y);
    a.Field("z", z);
  }
};

/// When a fault acts. Exactly one of `at_s` or `every` (≠ "none") is given.
///   at_s: once, at that time.
///   every: gait_cycle — at the start of each gait cycle of two steps (the support exchanges
///          that begin a right-support step), from from_s on;
///          step — at every support exchange from from_s on;
///          period — every period_s seconds from from_s on.
struct TriggerSpec {
  std::optional<double> at_s;
  std::string every{"none"};
  double period_s{0.0};
  double from_s{0.0};
  double until_s{std::numeric_limits<double>::infinity()};

  template <class A>
  void Visit(A& a) {
    a.Field("at_s", at_s, Range::NonNegative());
    a.Choice("every", every, {"none", "gait_cycle", "step", "period"});
    a.Field("period_s", period_s, Range::NonNegative());
    a.Field("from_s", from_s, Range::NonNegative());
    // JSON has no infinity: an open end is absent or null.
    std::optional<double> u;
    if (std::isfinite(until_s)) u = until_s;
    a.Field("until_s", u, Range::NonNegative());
    if constexpr (A::kLoading) until_s = u ? *u : std::numeric_limits<double>::infinity();
  }
};

/// One fault of the campaign, addressed to a channel the plant declares.
struct FaultSpec {
  std::string channel;                    ///< e.g. "push.com"
  TriggerSpec trigger;
  Vec3Distribution force_N;               ///< pushes: force through the COM / on the torso [N]
  Distribution duration_s{Distribution::Fixed(0.05)};  ///< pushes: pulse duration [s]

  template <class A>
  void Visit(A& a) {
    a.Required("channel", channel);
    a.Required("trigger", trigger);
    a.Field("force_N", force_N);
    a.Field("duration_s", duration_s);
  }
};

/// The velocity command until `until_s` (segments in increasing time order).
struct GaitSegment {
  double until_s{0.0};
  double vx_mps{0.0};
  double vy_mps{0.0};
  double vyaw_radps{0.0};

  template <class A>
  void Visit(A& a) {
    a.Required("until_s", until_s, Range::Positive());
    a.Field("vx_mps", vx_mps);
    a.Field("vy_mps", vy_mps);
    a.Field("vyaw_radps", vyaw_radps);
  }
};

/// `robot:` a path to a robot spec file (relative to the campaign file) or the spec inline.
struct RobotRef {
  RobotSpec spec;
  void Load(const ConfigNode& n);
  nlohmann::json ToJson() const { return gaitproof::ToJson(spec); }
};

/// `requirements:` a path to a requirement set file or the set inline.
struct RequirementsRef {
  RequirementSet set;
  void Load(const ConfigNode& n);
  nlohmann::json ToJson() const { return gaitproof::ToJson(set); }
};

struct Campaign {
  std::string name;
  std::string description;
  std::string plant{"lipm"};
  LipmOptions lipm;                 ///< options of the LIPM plant (used when plant = lipm)
  RobotRef robot;
  ControllerOptions controller;
  std::vector<GaitSegment> gait;
  double duration_s{20.0};
  std::int64_t episodes{100};
  std::uint64_t seed{0};
  RequirementsRef requirements;
  std::vector<FaultSpec> faults;

  template <class A>
  void Visit(A& a) {
    a.Required("name", name);
    a.Field("description", description);
    a.Choice("plant", plant, {"lipm", "gtx3"}, true);
    a.Field("lipm", lipm);
    a.Required("robot", robot);
    a.Field("controller", controller);
    a.Required("gait", gait);
    a.Field("duration_s", duration_s, Range::Positive());
    a.Field("episodes", episodes, Range::Closed(1.0, 1e12));
    a.Field("seed", seed, Range::Closed(0.0, 9.007199254740992e15));
    a.Required("requirements", requirements);
    a.Field("faults", faults);
  }

  /// The velocity command at time t (the first segment whose until_s exceeds t; the last one
  /// holds after its end).
  VelocityCommand CommandAt(double t_s) const;
};

/// Loads and fully validates a campaign file: every referenced file, every key, every range,
/// the fault channels against the plant's declared channels. Throws InputError.
Campaign LoadCampaign(const std::string& file);
/// Loads a resolved campaign (the manifest's config JSON). `origin` names it in errors.
Campaign LoadResolvedCampaign(const nlohmann::json& resolved, const std::string& origin);
/// The resolved campaign as JSON and its SHA-256 (the config hash).
nlohmann::json ResolvedJson(const Campaign& c);
std::string ConfigHash(const Campaign& c);

}  // namespace gaitproof
