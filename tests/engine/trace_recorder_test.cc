// The trace recorder (engine/trace_recorder.h): every column's value is the quantity its name
// says, the columns are those of TraceColumns() in order, and margins land in their columns.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include "core/requirements.h"
#include "engine/loop_pieces_util.h"
#include "engine/trace_recorder.h"
#include "monitors/stl_signals.h"

using namespace gaitproof;
using gaitproof::testing::PieceCampaign;

namespace {

/// A tick whose every quantity is distinct, read back by column name.
struct DistinctTick {
  Feedback fb;
  StepCommand cmd;
  Truth truth;
  DistinctTick() {
    fb.support = Side::kLeft;
    fb.com_A = Vec2(0.011, 0.012);
    fb.com_vel_A = Vec2(0.013, 0.014);
    cmd.t_step_s = 0.21;
    cmd.nominal_remaining_s = 0.22;
    cmd.zmp_A = Vec2(0.023, 0.024);
    cmd.time_to_touchdown_s = 0.25;
    cmd.step_A = Vec2(0.026, 0.027);
    truth.support = Side::kLeft;
    truth.step_count = 7;
    truth.feet[1].pose.p_W = Vec2(0.5, 0.25);  // yaw 0: {A} is {W} shifted
    truth.com_W = Vec3(0.6, 0.3, 0.28);
    truth.com_vel_W = Vec3(0.2, -0.1, 0.0);
    truth.zmp_W = Vec2(0.52, 0.27);
    truth.omega0_radps = 4.0;
  }
};

}  // namespace

TEST_CASE("TraceColumns are the names of the column table, in order, each once") {
  const auto& specs = TraceColumnSpecs();
  const auto& names = TraceColumns();
  REQUIRE(names.size() == specs.size());
  std::set<std::string> seen;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    CHECK(names[i] == specs[i].name);
    CHECK(seen.insert(names[i]).second);
  }
  CHECK(names.front() == "t");
  CHECK(MarginColumn("ZMP-01") == "margin_ZMP-01");
}

TEST_CASE("Each trace column holds the quantity its name says") {
  const DistinctTick s;
  const Vec3 push(3.0, -4.0, 5.0);
  const TraceTick tick(1.25, s.fb, s.cmd, s.truth, push);
  auto value = [&](const std::string& name) {
    for (const TraceColumnSpec& c : TraceColumnSpecs())
      if (name == c.name) return c.value(tick);
    FAIL("no column " << name);
    return 0.0;
  };
  CHECK(value("t") == 1.25);
  CHECK(value("lambda") == Lambda(Side::kLeft));
  CHECK(value("t_step") == 0.21);
  CHECK(value("T_nominal_remaining") == 0.22);
  CHECK(value("est_cx") == 0.011);
  CHECK(value("est_vx") == 0.013);
  CHECK(value("est_cy") == 0.012);
  CHECK(value("est_vy") == 0.014);
  CHECK(value("x_offset") == 0.023);
  CHECK(value("y_offset") == 0.024);
  CHECK(value("dT") == 0.25);
  CHECK(value("L_x") == 0.026);
  CHECK(value("L_y") == 0.027);
  CHECK(value("true_cx") == Approx(0.1));
  CHECK(value("true_cy") == Approx(0.05));
  CHECK(value("true_vx") == Approx(0.2));
  CHECK(value("true_vy") == Approx(-0.1));
  CHECK(value("zmp_x") == Approx(0.02));
  CHECK(value("zmp_y") == Approx(0.02));
  CHECK(value("cp_x_W") == Approx(0.6 + 0.2 / 4.0));
  CHECK(value("cp_y_W") == Approx(0.3 - 0.1 / 4.0));
  CHECK(value("cp_x") == Approx(0.6 + 0.2 / 4.0 - 0.5));
  CHECK(value("cp_y") == Approx(0.3 - 0.1 / 4.0 - 0.25));
  CHECK(value("step_count") == 7.0);
  CHECK(value("foot_x_W") == 0.5);
  CHECK(value("foot_y_W") == 0.25);
  CHECK(value("foot_yaw_W") == 0.0);
  CHECK(value("com_x_W") == 0.6);
  CHECK(value("com_y_W") == 0.3);
  CHECK(value("zmp_x_W") == 0.52);
  CHECK(value("zmp_y_W") == 0.27);
  CHECK(value("push_x_N") == 3.0);
  CHECK(value("push_y_N") == -4.0);
  CHECK(value("push_z_N") == 5.0);
}

TEST_CASE("A recorded row has its base columns, one margin per requirement and every formula signal") {
  const Campaign c = PieceCampaign("trace_row", "");
  const std::size_t n_req = c.requirements.set.requirements.size();
  Trace trace;
  TraceRecorder rec;
  rec.Start(&trace, c.requirements.set, c.robot.spec);
  REQUIRE(rec.on());
  REQUIRE(trace.columns.size() == kTraceBaseColumns + n_req + StlSignals().size() + kTraceSceneColumns);
  CHECK(trace.columns[kTraceBaseColumns] == MarginColumn(c.requirements.set.requirements[0].id));
  const DistinctTick s;
  for (int k = 0; k < 2; ++k) {
    rec.AddRow(TraceTick(0.008 * k, s.fb, s.cmd, s.truth, Vec3::Zero()));
    for (std::size_t i = 0; i < n_req; ++i) rec.AddMargin(static_cast<double>(10 * k + static_cast<int>(i)));
    rec.AddSignals(s.truth, s.cmd, 0.008);
  }
  REQUIRE(trace.rows.size() == 2);
  for (const auto& row : trace.rows) CHECK(row.size() == trace.columns.size());
  CHECK(trace.rows[1][kTraceBaseColumns + 1] == 11.0);
  rec.SetMargin(0, 1, -2.5);   // a delayed margin into an earlier row
  rec.SetMargin(5, 1, 99.0);   // a row that does not exist: ignored
  rec.SetMargin(-1, 1, 99.0);
  CHECK(trace.rows[0][kTraceBaseColumns + 1] == -2.5);
  CHECK(trace.rows[1][kTraceBaseColumns + 1] == 11.0);

  TraceRecorder off;
  off.Start(nullptr, c.requirements.set, c.robot.spec);
  CHECK(!off.on());
  off.SetMargin(0, 0, 1.0);  // no trace: nothing to write, nothing written
}

namespace {

/// A plant that offers two columns of its own, whose values count the rows taken.
class ColumnPlant final : public Plant {
 public:
  std::string Name() const override { return "columns"; }
  std::vector<std::string> FaultChannels() const override { return {}; }
  void Reset(const InitialState&, const RandomStream&) override {}
  Feedback GetFeedback() override { return {}; }
  void AddPush(const Push&) override {}
  void Advance(const StepCommand&, double) override {}
  const Truth& GetTruth() const override { return truth_; }
  void AppendTraceColumns(std::vector<std::string>* names, std::vector<double>* values) const override {
    if (names) names->insert(names->end(), {"own_a", "own_b"});
    if (values) values->insert(values->end(), {static_cast<double>(++reads_), -1.0});
  }

 private:
  Truth truth_;
  mutable int reads_{0};
};

}  // namespace

TEST_CASE("The scene columns and the plant's own columns follow the formula signals") {
  const Campaign c = PieceCampaign("trace_scene", "");
  const std::size_t n_req = c.requirements.set.requirements.size();
  Trace trace;
  TraceRecorder rec;
  ColumnPlant plant;
  rec.Start(&trace, c.requirements.set, c.robot.spec, &plant);
  const std::size_t scene = kTraceBaseColumns + n_req + StlSignals().size();
  REQUIRE(trace.columns.size() == scene + kTraceSceneColumns + 2);
  CHECK(trace.columns[scene] == "com_z_W");
  CHECK(trace.columns[scene + kTraceSceneColumns] == "own_a");
  CHECK(trace.columns.back() == "own_b");
  DistinctTick s;
  s.truth.feet[0].pose = Pose2{Vec2(-0.1, 0.2), 0.3};
  s.truth.feet[0].in_contact = true;
  for (int k = 0; k < 2; ++k) {
    rec.AddRow(TraceTick(0.008 * k, s.fb, s.cmd, s.truth, Vec3::Zero()));
    for (std::size_t i = 0; i < n_req; ++i) rec.AddMargin(0.0);
    rec.AddSignals(s.truth, s.cmd, 0.008);
  }
  for (const auto& row : trace.rows) REQUIRE(row.size() == trace.columns.size());
  CHECK(trace.Values("com_z_W")[1] == 0.28);
  CHECK(trace.Values("foot_r_x_W")[1] == -0.1);
  CHECK(trace.Values("foot_r_y_W")[1] == 0.2);
  CHECK(trace.Values("foot_r_yaw_W")[1] == 0.3);
  CHECK(trace.Values("foot_r_contact")[1] == 1.0);
  CHECK(trace.Values("foot_l_x_W")[1] == 0.5);
  CHECK(trace.Values("foot_l_y_W")[1] == 0.25);
  CHECK(trace.Values("foot_l_contact")[1] == 0.0);
  CHECK(trace.Values("own_a") == std::vector<double>{1.0, 2.0});  // read once per row, at AddRow
  CHECK(trace.Values("own_b")[0] == -1.0);
}
