#pragma once
/// The Controller interface and its options. Controllers read only Feedback (never Truth) and
/// know no plant (docs/architecture.md §6: src/control knows no plant).
#include <memory>
#include <string>

#include "core/config.h"
#include "core/plant.h"
#include "core/robot_spec.h"
#include "core/seam.h"

namespace gaitproof {

struct ControllerOptions {
  std::string kind{"capture_step"};  ///< "capture_step" (paper, closed loop) or "open_loop"
  double period_s{0.008};            ///< control period (GTX-III servo cycle, docs/plants.md §2.1)
  /// Open-loop baseline only: capture-point tracking gain k of the ankle strategy
  /// p = p_ref + (1 + k)(ξ − ξ_ref); tracking off keeps p = p_ref (docs/controller.md §3).
  double open_loop_cp_gain{1.0};
  bool open_loop_cp_tracking{true};

  template <class A>
  void Visit(A& a) {
    a.Choice("kind", kind, {"capture_step", "open_loop"});
    a.Field("period_s", period_s, Range::OpenClosed(0.0, 0.1));
    a.Field("open_loop_cp_gain", open_loop_cp_gain, Range::Positive());
    a.Field("open_loop_cp_tracking", open_loop_cp_tracking);
  }
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string Name() const = 0;
  /// The nominal start-of-step COM state for walking at `v` with the right foot supporting
  /// (docs/controller.md §4, "Nominal start-of-step state"): where plants start an episode.
  virtual InitialState NominalStart(const VelocityCommand& v) const = 0;
  /// Starts walking; `fb` is the feedback at t = 0.
  virtual void Reset(const Feedback& fb, const VelocityCommand& v) = 0;
  /// One control period: computes the step command from the feedback. A change of
  /// `fb.support` (or of `fb.step_count`) is the support exchange.
  virtual StepCommand Update(const Feedback& fb, const VelocityCommand& v) = 0;
};

/// Creates the controller named by `options.kind`. Throws InputError for an unknown kind.
std::unique_ptr<Controller> MakeController(const ControllerOptions& options, const RobotSpec& spec);

}  // namespace gaitproof
