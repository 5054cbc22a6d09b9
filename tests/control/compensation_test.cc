// src/control: switching each of the five compensations off on its own (docs/controller.md §5.7).
#include <catch2/catch.hpp>

#include <string>

#include "control/capture_step.h"
#include "control/control_test_util.h"
#include "core/config.h"
#include "core/error.h"

using namespace gaitproof;
using namespace gaitproof::control;
using namespace gaitproof::control::testing;

namespace {

const VelocityCommand kWalk = Cmd(0.0625, 0.0);

/// A disturbed cycle (TV-4's state pushed forward and to the left) in which every output leaves
/// its nominal value, with the compensations `on`.
StepOutputs Disturbed(const Compensations& on) {
  ControlParams p = DefaultParams();
  p.compensation = on;
  AxisPair c = Tv4State();
  c.x.v += 0.20;
  c.y.v += 0.15;
  const StepOutputs prev = NominalOutputs(p, kWalk, Side::kRight, 0.5);
  return ComputeCaptureStep(p, Input(c, Side::kRight, 0.5, 0.3, kWalk), prev);
}

struct Outputs {
  double zy, dT, Ly, zx, Lx;
};
Outputs Of(const StepOutputs& o) { return {o.zmp_A.y(), o.time_to_step_s, o.step_A.y(), o.zmp_A.x(), o.step_A.x()}; }

ControllerOptions LoadOptions(const std::string& yaml) {
  ControllerOptions o;
  LoadValue(ConfigNode(YAML::Load(yaml), "c.yaml", "controller"), o, Range::Any());
  return o;
}

}  // namespace

TEST_CASE("Every output of the disturbed test cycle leaves its nominal value with all compensations on") {
  const Outputs full = Of(Disturbed({}));
  const StepOutputs nom = NominalOutputs(DefaultParams(), kWalk, Side::kRight, 0.5);
  CHECK(full.zy != Approx(nom.zmp_A.y()).margin(1e-4));
  CHECK(full.dT != Approx(nom.time_to_step_s).margin(1e-4));
  CHECK(full.Ly != Approx(nom.step_A.y()).margin(1e-4));
  CHECK(full.zx != Approx(nom.zmp_A.x()).margin(1e-4));
  CHECK(full.Lx != Approx(nom.step_A.x()).margin(1e-4));
}

TEST_CASE("A compensation switched off holds its own output nominal and leaves the outputs before it alone") {
  const Outputs full = Of(Disturbed({}));
  const StepOutputs nom = NominalOutputs(DefaultParams(), kWalk, Side::kRight, 0.5);
  SECTION("Z_y") {
    Compensations on;
    on.zmp_y = false;
    const Outputs o = Of(Disturbed(on));
    CHECK(o.zy == nom.zmp_A.y());
  }
  SECTION("dT") {
    Compensations on;
    on.step_time = false;
    const StepOutputs s = Disturbed(on);
    const Outputs o = Of(s);
    CHECK(o.zy == full.zy);
    CHECK(o.dT == nom.time_to_step_s);
    CHECK(s.timing == TimingCase::kPlanned);
  }
  SECTION("L_y: only its own output changes") {
    Compensations on;
    on.step_width = false;
    const Outputs o = Of(Disturbed(on));
    CHECK(o.zy == full.zy);
    CHECK(o.dT == full.dT);
    CHECK(o.Ly == nom.step_A.y());
    CHECK(o.zx == full.zx);
    CHECK(o.Lx == full.Lx);
  }
  SECTION("Z_x") {
    Compensations on;
    on.zmp_x = false;
    const Outputs o = Of(Disturbed(on));
    CHECK(o.zy == full.zy);
    CHECK(o.dT == full.dT);
    CHECK(o.Ly == full.Ly);
    CHECK(o.zx == nom.zmp_A.x());
    CHECK(o.Lx != full.Lx);  // L_x is computed from the end state Z_x gives
  }
  SECTION("L_x: only its own output changes") {
    Compensations on;
    on.step_length = false;
    const Outputs o = Of(Disturbed(on));
    CHECK(o.zy == full.zy);
    CHECK(o.dT == full.dT);
    CHECK(o.Ly == full.Ly);
    CHECK(o.zx == full.zx);
    CHECK(o.Lx == nom.step_A.x());
  }
}

TEST_CASE("Compensation options load and write only when one is off and are refused for the open loop") {
  const ControllerOptions def = LoadOptions("{kind: capture_step}");
  CHECK(def.compensation.All());
  CHECK_FALSE(ToJson(def).contains("compensation"));
  const ControllerOptions off = LoadOptions("{kind: capture_step, compensation: {step_time: false}}");
  CHECK_FALSE(off.compensation.step_time);
  CHECK(off.compensation.zmp_y);
  CHECK(ToJson(off)["compensation"]["step_time"] == false);
  auto error = [](const std::string& yaml) {
    try {
      (void)LoadOptions(yaml);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(error("{kind: open_loop, compensation: {zmp_x: false}}"),
             Catch::Contains("c.yaml") && Catch::Contains("controller.compensation") && Catch::Contains("capture_step"));
  CHECK_THAT(error("{compensation: {step_lenght: false}}"), Catch::Contains("step_lenght"));
  CHECK_THAT(error("{compensation: {zmp_y: maybe}}"), Catch::Contains("controller.compensation.zmp_y"));
  CHECK(error("{kind: open_loop, compensation: {zmp_x: true}}").empty());
}
