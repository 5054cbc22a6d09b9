#pragma once
/// The one Plant interface (architecture.md). A plant owns its mutable state; one instance
/// runs one episode at a time on one thread. Numerical failure never throws out of `Advance`:
/// it is reported through `truth().solver`.
#include <cstdint>
#include <string>
#include <vector>

#include "core/random.h"
#include "core/seam.h"

namespace gaitproof {

/// Work counters, for benchmarks and the solver-health record.
struct PlantCounters {
  std::int64_t integrator_steps{0};
  std::int64_t rhs_evaluations{0};
  std::int64_t reinitialisations{0};
};

/// The walking state a plant starts from.
struct InitialState {
  Side support{Side::kRight};
  Vec2 com_A{0.0, 0.0};
  Vec2 com_vel_A{0.0, 0.0};
};

class Plant {
 public:
  virtual ~Plant() = default;

  /// Registry name ("lipm", "gtx3").
  virtual std::string Name() const = 0;

  /// Fault channels this plant declares ("push.com", "feedback.state_noise", ...). A campaign
  /// naming any other channel is refused before it runs.
  virtual std::vector<std::string> FaultChannels() const = 0;

  /// Starts an episode at t = 0 with the support foot's ankle at the origin of {W}, yaw 0,
  /// and the COM state `initial` (in that foot's frame {A}; the LIPM honours it exactly, a
  /// multibody plant approaches it with its own start-up). `rng` is the episode's stream for
  /// plant-internal randomness (sensor noise, per-episode biases).
  virtual void Reset(const InitialState& initial, const RandomStream& rng) = 0;

  /// What the controller may read at the current time (sensor models and sensor faults are
  /// applied here).
  virtual Feedback GetFeedback() = 0;

  /// Schedules a push. Pushes may overlap; each is an interval of constant force.
  virtual void AddPush(const Push& push) = 0;

  /// Applies `command` and advances the plant by `dt_s` seconds. If the command's
  /// time_to_touchdown_s falls inside the interval, the support exchange happens inside it.
  virtual void Advance(const StepCommand& command, double dt_s) = 0;

  /// Ground truth at the current time.
  virtual const Truth& GetTruth() const = 0;

  virtual PlantCounters Counters() const { return {}; }
};

}  // namespace gaitproof
