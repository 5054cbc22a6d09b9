#pragma once
// Helpers for the tests of the episode loop's pieces (engine/trigger_schedule.h,
// engine/seam_faults.h, engine/monitor_bank.h, engine/result_builder.h): a campaign from a
// few lines, a plant that records the pushes it is given, and a gait state made up tick by
// tick.
#include <cmath>
#include <string>
#include <vector>

#include "core/plant.h"
#include "engine/campaign.h"
#include "engine/engine_test_util.h"

namespace gaitproof::testing {

/// The LIPM campaign of `faults` (a `faults:` block, or nothing), 4 s at the default period.
inline Campaign PieceCampaign(const std::string& name, const std::string& faults) {
  const auto dir = ScratchDir("pieces_" + name);
  return LoadCampaign(WriteCampaign(dir, "c.yaml",
                                    "name: " + name + "\nplant: lipm\ngait:\n  - {until_s: 4.0, vx_mps: 0.0625}\n"
                                    "duration_s: 4.0\nepisodes: 1\nseed: 3\n" + faults));
}

/// Records the pushes it is given; its truth is whatever the test sets.
class RecordingPlant : public Plant {
 public:
  std::string Name() const override { return "recording"; }
  std::vector<std::string> FaultChannels() const override { return {"push.com"}; }
  void Reset(const InitialState&, const RandomStream&) override {}
  Feedback GetFeedback() override { return {}; }
  void AddPush(const Push& p) override { pushes.push_back(p); }
  void Advance(const StepCommand&, double) override {}
  const Truth& GetTruth() const override { return truth; }

  Truth truth;
  std::vector<Push> pushes;
};

/// A gait of steps of `step_s` seconds, the first on the right foot, both plant and controller
/// exchanging at k·step_s: the truth and the feedback at time t.
struct MadeUpGait {
  double step_s;
  Truth TruthAt(double t) const {
    Truth tr;
    tr.t_s = t;
    tr.step_count = static_cast<std::int64_t>(std::floor(t / step_s + 1e-9));
    tr.t_since_exchange_s = t - static_cast<double>(tr.step_count) * step_s;
    tr.support = tr.step_count % 2 == 0 ? Side::kRight : Side::kLeft;
    tr.feet[FootIndex(tr.support)].in_contact = true;
    return tr;
  }
  Feedback FeedbackAt(double t) const {
    const Truth tr = TruthAt(t);
    Feedback fb;
    fb.t_s = t;
    fb.step_count = tr.step_count;
    fb.support = tr.support;
    return fb;
  }
};

}  // namespace gaitproof::testing
