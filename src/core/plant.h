#pragma once
/// The one Plant interface (docs/architecture.md §1, docs/plants.md). A plant owns its mutable
/// state; one instance runs one episode at a time on one thread. Numerical failure never throws out
/// of `Advance`: it is reported through `truth().solver`.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"

#include "core/random.h"
#include "core/seam.h"

namespace gaitproof {

/// Work counters, for benchmarks and the solver-health record.
struct PlantCounters {
  std::int64_t integrator_steps{0};
  std::int64_t rhs_evaluations{0};
  std::int64_t reinitialisations{0};
};

/// A fault acting on one of the plant's declared channels over [t_start_s, t_end_s). The
/// campaign engine resolves the fault's distributions and triggers into this concrete form;
/// the plant applies it to the signal named by `channel`.
struct ChannelFault {
  std::string channel;        ///< one of Plant::FaultChannels(), e.g. "imu.gyro", "servo.l_knee"
  std::string type;           ///< "bias", "scale", "noise", "delay", "stuck", "dropout", ...
  std::vector<double> value;  ///< parameters in the channel's units (one per component)
  double t_start_s{0.0};
  double t_end_s{std::numeric_limits<double>::infinity()};
};

/// Evidence that a fault took effect: when it first changed its signal and by how much.
struct FaultEvidence {
  std::size_t fault_index{0};           ///< order of AddChannelFault calls
  std::optional<double> t_active_s;     ///< first time the fault changed the signal
  double max_abs_effect{0.0};           ///< largest |faulted − clean| seen, channel units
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

  /// Fault channels this plant declares ("push.com", "imu.gyro", ...). A campaign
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

  /// Adds a fault on a declared channel. Throws InputError naming the channel and type when
  /// the plant does not support it (a fault is never accepted and silently ignored).
  virtual void AddChannelFault(const ChannelFault& fault) {
    throw InputError("plant '" + Name() + "' has no fault channel '" + fault.channel +
                     "' accepting type '" + fault.type + "'");
  }
  /// Evidence for each fault added with AddChannelFault, in order.
  virtual std::vector<FaultEvidence> Evidence() const { return {}; }

  /// Applies `command` and advances the plant by `dt_s` seconds. If the command's
  /// time_to_touchdown_s falls inside the interval, the support exchange happens inside it.
  virtual void Advance(const StepCommand& command, double dt_s) = 0;

  /// Ground truth at the current time.
  virtual const Truth& GetTruth() const = 0;

  virtual PlantCounters Counters() const { return {}; }

  /// The plant's own per-tick trace columns (engine/trace_recorder.h appends them last, for the
  /// replay page: docs/replay.md): appends their names to `names` when it is non-null and their
  /// values at the current time to `values` when it is non-null, in the same order. Reads only.
  virtual void AppendTraceColumns(std::vector<std::string>* names, std::vector<double>* values) const {
    (void)names;
    (void)values;
  }
};

}  // namespace gaitproof
