#pragma once
/// The engine-channel faults of one episode (engine/faults.h): feedback.com on the COM
/// estimate the controller reads, command.zmp and command.step on the command it sends, each
/// gated by its trigger's window and gait condition. The faults of a seam act in the order of
/// the campaign's faults.
#include <array>
#include <cstddef>
#include <vector>

#include "engine/fault_signal.h"
#include "core/seam.h"
#include "engine/campaign.h"
#include "engine/faults.h"

namespace gaitproof {

class SeamFaults {
 public:
  /// Starts an episode with no faults; `nominal_step_s` scales the gait conditions' phases.
  void Start(double nominal_step_s);
  /// Adds fault `fault` of the campaign on `channel` (its window is in `fault`), gated by
  /// `gate` (kept by reference until the episode ends).
  void Add(std::size_t fault, const EngineChannel& channel, const GaitCondition& gate, ChannelFault spec,
           RandomStream noise);

  /// feedback.com: the COM estimate of `fb` at tick `t_s`, in {W} through the support foot of
  /// `truth` (the state at the start of the tick), so a delayed or stuck estimate stays a point
  /// in the world across exchanges.
  void ApplyToFeedback(double t_s, const Truth& truth, Feedback& fb);
  /// command.zmp, then command.step, on the command the controller sent at tick `t_s`.
  void ApplyToCommand(double t_s, const Truth& truth, StepCommand& cmd);

  /// The signal of campaign fault `fault`, or null when it is not an engine-channel fault of
  /// this episode.
  const FaultSignal* Signal(std::size_t fault) const;

 private:
  struct Entry {
    std::size_t fault;
    Seam seam;
    const GaitCondition* gate;
    FaultSignal signal;
  };
  /// Applies the faults of `seam` to the sample x (in place); true if any acted on it.
  bool Apply(Seam seam, double t_s, const Truth& truth, double* x);

  double nominal_step_s_{0.0};
  std::vector<Entry> entries_;
  std::array<bool, 3> any_{{false, false, false}};
};

}  // namespace gaitproof
