// The seam faults (engine/seam_faults.h): an engine-channel fault moves what the controller
// reads or sends, inside its window and gait condition only, in the frame its channel names.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/faults.h"
#include "engine/loop_pieces_util.h"
#include "engine/seam_faults.h"

using namespace gaitproof;
using gaitproof::testing::PieceCampaign;

namespace {

SeamFaults SeamsOf(const Campaign& c, std::vector<double> value) {
  SeamFaults seams;
  seams.Start(c.robot.spec.gait.step_time_s);
  const EngineChannel* ch = FindEngineChannel(c.faults[0].channel);
  REQUIRE(ch);
  seams.Add(0, *ch, c.faults[0].trigger.gait, ChannelFaultFor(c, 0, std::move(value)), RandomStream(3, 0, "noise"));
  return seams;
}

}  // namespace

TEST_CASE("A command.zmp bias moves the commanded ZMP inside its window only") {
  const Campaign c = PieceCampaign(
      "seam_zmp", "faults:\n  - {channel: command.zmp, type: bias, offset: [0.01, -0.02], trigger: {from_s: 1, until_s: 2}}\n");
  SeamFaults seams = SeamsOf(c, {0.01, -0.02});
  const Truth truth;
  for (double t : {0.5, 1.5, 2.5}) {
    StepCommand cmd;
    cmd.zmp_A = Vec2(0.1, 0.2);
    cmd.step_A = Vec2(0.3, 0.4);
    seams.ApplyToCommand(t, truth, cmd);
    const bool inside = t >= 1.0 && t < 2.0;
    CHECK(cmd.zmp_A.x() == (inside ? 0.1 + 0.01 : 0.1));
    CHECK(cmd.zmp_A.y() == (inside ? 0.2 - 0.02 : 0.2));
    CHECK(cmd.step_A.x() == 0.3);  // another seam's signal
    CHECK(cmd.step_A.y() == 0.4);
  }
  REQUIRE(seams.Signal(0));
  CHECK(seams.Signal(0)->t_open_s() == Approx(1.5));
  CHECK(seams.Signal(1) == nullptr);
}

TEST_CASE("A seam fault's gait condition gates it tick by tick") {
  const Campaign c = PieceCampaign(
      "seam_gate", "faults:\n  - {channel: command.step, type: bias, offset: 0.05, trigger: {support: left}}\n");
  SeamFaults seams = SeamsOf(c, {0.05, 0.05, 0.05});
  Truth truth;
  StepCommand right;
  truth.support = Side::kRight;
  seams.ApplyToCommand(0.1, truth, right);
  CHECK(right.step_A.x() == StepCommand{}.step_A.x());
  CHECK(right.step_yaw_rad == 0.0);
  StepCommand left;
  truth.support = Side::kLeft;
  seams.ApplyToCommand(0.2, truth, left);
  CHECK(left.step_A.x() == StepCommand{}.step_A.x() + 0.05);
  CHECK(left.step_A.y() == StepCommand{}.step_A.y() + 0.05);
  CHECK(left.step_yaw_rad == 0.05);
}

TEST_CASE("A feedback.com bias acts in the world frame, through the support foot's pose") {
  const Campaign c = PieceCampaign(
      "seam_com", "faults:\n  - {channel: feedback.com, type: bias, offset: [0.01, 0, 0, 0], trigger: {from_s: 0}}\n");
  SeamFaults seams = SeamsOf(c, {0.01, 0.0, 0.0, 0.0});
  Truth truth;
  truth.support = Side::kRight;
  truth.feet[0].pose.p_W = Vec2(1.0, 2.0);
  truth.feet[0].pose.yaw_rad = M_PI / 2;  // {A}'s x is {W}'s y
  Feedback fb;
  fb.support = Side::kRight;
  fb.com_A = Vec2(0.02, 0.03);
  fb.com_vel_A = Vec2(0.4, 0.0);
  seams.ApplyToFeedback(0.5, truth, fb);
  // +0.01 along {W}'s x is −0.01 along {A}'s y.
  CHECK(fb.com_A.x() == Approx(0.02).margin(1e-12));
  CHECK(fb.com_A.y() == Approx(0.03 - 0.01).margin(1e-12));
  CHECK(fb.com_vel_A.x() == Approx(0.4).margin(1e-12));
  CHECK(fb.com_vel_A.y() == Approx(0.0).margin(1e-12));
}

TEST_CASE("Without seam faults the feedback and the command pass untouched") {
  const Campaign c = PieceCampaign("seam_none", "");
  SeamFaults seams;
  seams.Start(c.robot.spec.gait.step_time_s);
  const Truth truth;
  Feedback fb;
  fb.com_A = Vec2(0.02, 0.03);
  StepCommand cmd;
  seams.ApplyToFeedback(1.0, truth, fb);
  seams.ApplyToCommand(1.0, truth, cmd);
  CHECK(fb.com_A == Vec2(0.02, 0.03));
  CHECK(cmd.zmp_A == StepCommand{}.zmp_A);
  CHECK(cmd.step_A == StepCommand{}.step_A);
  CHECK(seams.Signal(0) == nullptr);
}
