#include "engine/trace_recorder.h"

#include "monitors/stl_signals.h"

namespace gaitproof {

TraceTick::TraceTick(double t_s, const Feedback& feedback, const StepCommand& command, const Truth& truth_start,
                     const Vec3& push_W)
    : t(t_s), fb(feedback), cmd(command), truth(truth_start), foot(truth_start.SupportFoot().pose) {
  com_W = Vec2(truth.com_W.x(), truth.com_W.y());
  vel_W = Vec2(truth.com_vel_W.x(), truth.com_vel_W.y());
  com_A = foot.ToLocal(com_W);
  vel_A = foot.DirToLocal(vel_W);
  zmp_A = foot.ToLocal(truth.zmp_W);
  cp_W = truth.CapturePointW();
  cp_A = foot.ToLocal(cp_W);
  push = push_W;
}

const std::array<TraceColumnSpec, kTraceBaseColumns>& TraceColumnSpecs() {
  using T = const TraceTick&;
  static const std::array<TraceColumnSpec, kTraceBaseColumns> kSpecs = {{
      {"t", [](T s) { return s.t; }},
      {"lambda", [](T s) { return Lambda(s.fb.support); }},
      {"t_step", [](T s) { return s.cmd.t_step_s; }},
      {"T_nominal_remaining", [](T s) { return s.cmd.nominal_remaining_s; }},
      {"est_cx", [](T s) { return s.fb.com_A.x(); }},
      {"est_vx", [](T s) { return s.fb.com_vel_A.x(); }},
      {"est_cy", [](T s) { return s.fb.com_A.y(); }},
      {"est_vy", [](T s) { return s.fb.com_vel_A.y(); }},
      {"y_offset", [](T s) { return s.cmd.zmp_A.y(); }},
      {"dT", [](T s) { return s.cmd.time_to_touchdown_s; }},
      {"L_y", [](T s) { return s.cmd.step_A.y(); }},
      {"x_offset", [](T s) { return s.cmd.zmp_A.x(); }},
      {"L_x", [](T s) { return s.cmd.step_A.x(); }},
      {"true_cx", [](T s) { return s.com_A.x(); }},
      {"true_vx", [](T s) { return s.vel_A.x(); }},
      {"true_cy", [](T s) { return s.com_A.y(); }},
      {"true_vy", [](T s) { return s.vel_A.y(); }},
      {"zmp_x", [](T s) { return s.zmp_A.x(); }},
      {"zmp_y", [](T s) { return s.zmp_A.y(); }},
      {"cp_x", [](T s) { return s.cp_A.x(); }},
      {"cp_y", [](T s) { return s.cp_A.y(); }},
      {"step_count", [](T s) { return static_cast<double>(s.truth.step_count); }},
      {"foot_x_W", [](T s) { return s.foot.p_W.x(); }},
      {"foot_y_W", [](T s) { return s.foot.p_W.y(); }},
      {"foot_yaw_W", [](T s) { return s.foot.yaw_rad; }},
      {"com_x_W", [](T s) { return s.com_W.x(); }},
      {"com_y_W", [](T s) { return s.com_W.y(); }},
      {"zmp_x_W", [](T s) { return s.truth.zmp_W.x(); }},
      {"zmp_y_W", [](T s) { return s.truth.zmp_W.y(); }},
      {"cp_x_W", [](T s) { return s.cp_W.x(); }},
      {"cp_y_W", [](T s) { return s.cp_W.y(); }},
      {"push_x_N", [](T s) { return s.push.x(); }},
      {"push_y_N", [](T s) { return s.push.y(); }},
      {"push_z_N", [](T s) { return s.push.z(); }},
  }};
  return kSpecs;
}

const std::array<TraceColumnSpec, kTraceSceneColumns>& SceneColumnSpecs() {
  using T = const TraceTick&;
  static const std::array<TraceColumnSpec, kTraceSceneColumns> kSpecs = {{
      {"com_z_W", [](T s) { return s.truth.com_W.z(); }},
      {"foot_r_x_W", [](T s) { return s.truth.feet[0].pose.p_W.x(); }},
      {"foot_r_y_W", [](T s) { return s.truth.feet[0].pose.p_W.y(); }},
      {"foot_r_yaw_W", [](T s) { return s.truth.feet[0].pose.yaw_rad; }},
      {"foot_r_contact", [](T s) { return s.truth.feet[0].in_contact ? 1.0 : 0.0; }},
      {"foot_l_x_W", [](T s) { return s.truth.feet[1].pose.p_W.x(); }},
      {"foot_l_y_W", [](T s) { return s.truth.feet[1].pose.p_W.y(); }},
      {"foot_l_yaw_W", [](T s) { return s.truth.feet[1].pose.yaw_rad; }},
      {"foot_l_contact", [](T s) { return s.truth.feet[1].in_contact ? 1.0 : 0.0; }},
  }};
  return kSpecs;
}

const std::vector<std::string>& TraceColumns() {
  static const std::vector<std::string> kColumns = [] {
    std::vector<std::string> names;
    for (const TraceColumnSpec& c : TraceColumnSpecs()) names.emplace_back(c.name);
    return names;
  }();
  return kColumns;
}

std::string MarginColumn(const std::string& requirement_id) { return "margin_" + requirement_id; }

const std::vector<stl::Signal>& FormulaSignals() { return StlSignals(); }

TraceRecorder::TraceRecorder() = default;
TraceRecorder::~TraceRecorder() = default;

void TraceRecorder::Start(Trace* trace, const RequirementSet& set, const RobotSpec& spec, const Plant* plant) {
  trace_ = trace;
  plant_ = plant;
  signals_.reset();
  if (!trace_) return;
  trace_->columns = TraceColumns();
  for (const Requirement& r : set.requirements) trace_->columns.push_back(MarginColumn(r.id));
  for (const stl::Signal& s : StlSignals()) trace_->columns.push_back(s.name);
  for (const TraceColumnSpec& c : SceneColumnSpecs()) trace_->columns.emplace_back(c.name);
  if (plant_) plant_->AppendTraceColumns(&trace_->columns, nullptr);
  trace_->rows.clear();
  width_ = trace_->columns.size();
  signals_ = std::make_unique<StlSignalSampler>(spec, std::vector<int>{});
}

void TraceRecorder::AddRow(const TraceTick& tick) {
  std::vector<double> row;
  row.reserve(width_);
  for (const TraceColumnSpec& c : TraceColumnSpecs()) row.push_back(c.value(tick));
  trace_->rows.push_back(std::move(row));
  tail_.clear();
  for (const TraceColumnSpec& c : SceneColumnSpecs()) tail_.push_back(c.value(tick));
  if (plant_) plant_->AppendTraceColumns(nullptr, &tail_);
}

void TraceRecorder::SetMargin(std::int64_t tick, std::size_t requirement, double margin) {
  if (trace_ && tick >= 0 && static_cast<std::size_t>(tick) < trace_->rows.size())
    trace_->rows[static_cast<std::size_t>(tick)][kTraceBaseColumns + requirement] = margin;
}

void TraceRecorder::AddSignals(const Truth& truth, const StepCommand& cmd, double dt_s) {
  signals_->Observe(truth, cmd, dt_s);
  std::vector<double>& row = trace_->rows.back();
  row.insert(row.end(), signals_->values(), signals_->values() + signals_->size());
  row.insert(row.end(), tail_.begin(), tail_.end());
}

}  // namespace gaitproof
