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

/// Which of the paper's five compensations the capture-step controller applies
/// (docs/controller.md §5.7): each on by default; one switched off holds its output at the
/// nominal gait's value (Z_y = 0, dT = T̆, L_y = 2 s_y, Z_x = 0, L_x = 2 s_x) while the others are
/// computed as usual from it. For ablations (docs/ablation.md).
struct Compensations {
  bool zmp_y{true};        ///< 1) lateral ZMP offset Z_y (§5.1)
  bool step_time{true};    ///< 2) support-switching time dT (§5.2)
  bool step_width{true};   ///< 3) step width L_y (§5.3)
  bool zmp_x{true};        ///< 4) sagittal ZMP offset Z_x by Eq. S9 (§5.4)
  bool step_length{true};  ///< 5) step length L_x (§5.5)

  bool All() const { return zmp_y && step_time && step_width && zmp_x && step_length; }
  template <class A>
  void Visit(A& a) {
    a.Field("zmp_y", zmp_y);
    a.Field("step_time", step_time);
    a.Field("step_width", step_width);
    a.Field("zmp_x", zmp_x);
    a.Field("step_length", step_length);
  }
};

struct ControllerOptions {
  std::string kind{"capture_step"};  ///< "capture_step" (paper, closed loop) or "open_loop"
  double period_s{0.008};            ///< control period (GTX-III servo cycle, docs/plants.md §2.1)
  /// Open-loop baseline only: capture-point tracking gain k of the ankle strategy
  /// p = p_ref + (1 + k)(ξ − ξ_ref); tracking off keeps p = p_ref (docs/controller.md §3).
  double open_loop_cp_gain{1.0};
  bool open_loop_cp_tracking{true};
  /// capture_step only: the compensations applied (all by default).
  Compensations compensation;

  template <class A>
  void Visit(A& a) {
    a.Choice("kind", kind, {"capture_step", "open_loop"});
    a.Field("period_s", period_s, Range::OpenClosed(0.0, 0.1));
    a.Field("open_loop_cp_gain", open_loop_cp_gain, Range::Positive());
    a.Field("open_loop_cp_tracking", open_loop_cp_tracking);
    // Written only when one is off, so that campaigns without it keep their hash.
    if (A::kLoading || !compensation.All()) a.Field("compensation", compensation);
    if constexpr (A::kLoading) {
      if (kind != "capture_step" && !compensation.All())
        a.node().Child("compensation").Fail("the compensations are the capture-step controller's (kind capture_step), not '" + kind + "''s");
    }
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
