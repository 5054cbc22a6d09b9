#include "plants/lipm/lipm_plant.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "core/error.h"
#include "plants/lipm/segment_integrator.h"
#include "plants/lipm/lipm_dynamics.h"

namespace gaitproof {

void LipmOptions::Validate(const std::string& origin) const {
  auto fail = [&](const char* key, const std::string& what) {
    throw InputError(origin + ": key '" + key + "': " + what);
  };
  if (integrator != "cvode" && integrator != "closed_form" && integrator != "arkode_erk")
    fail("integrator", "expected one of cvode, arkode_erk, closed_form");
  if (cvode_method != "adams" && cvode_method != "bdf")
    fail("cvode_method", "expected one of adams, bdf");
  if (nonlinear_solver != "fixed_point" && nonlinear_solver != "newton")
    fail("nonlinear_solver", "expected one of fixed_point, newton");
  if (!(rtol > 0.0 && rtol < 1.0)) fail("rtol", "expected a number in (0, 1)");
  if (!(atol > 0.0 && std::isfinite(atol))) fail("atol", "expected a number > 0");
  if (!(nonlinear_convergence_coef > 0.0 && std::isfinite(nonlinear_convergence_coef)))
    fail("nonlinear_convergence_coef", "expected a number > 0");
  const int order_limit = cvode_method == "bdf" ? 5 : 12;
  if (max_order < 1 || max_order > order_limit)
    fail("max_order", "expected 1.." + std::to_string(order_limit) + " for " + cvode_method);
  if (max_steps_per_segment < 1) fail("max_steps_per_segment", "expected at least 1");
  if (!(divergence_guard_m > 0.0 && std::isfinite(divergence_guard_m)))
    fail("divergence_guard_m", "expected a number > 0");
  if (!(event_time_tolerance_s > 0.0 && event_time_tolerance_s < 1e-3))
    fail("event_time_tolerance_s", "expected a number in (0, 0.001)");
}

namespace {

class LipmPlant final : public Plant {
 public:
  LipmPlant(const RobotSpec& spec, const LipmOptions& options)
      : spec_(spec), options_(options) {
    GP_CHECK(spec.mass_kg > 0.0 && spec.com_height_m > 0.0 && spec.gravity_mps2 > 0.0,
             "robot spec '" << spec.name << "' needs positive mass, COM height and gravity");
    if (options_.integrator == "cvode") solver_ = lipm::MakeCvodeIntegrator(options_);
    if (options_.integrator == "arkode_erk") solver_ = lipm::MakeErkIntegrator(options_);
    pushes_.reserve(kPushCapacity);
    Reset(InitialState{}, RandomStream{});
  }

  std::string Name() const override { return "lipm"; }
  std::vector<std::string> FaultChannels() const override { return {"push.com"}; }

  // The LIPM is deterministic: `rng` is not drawn from.
  void Reset(const InitialState& initial, const RandomStream& /*rng*/) override {
    if (!AllFinite(initial.com_A) || !AllFinite(initial.com_vel_A))
      throw InputError("lipm plant: non-finite initial COM state");
    t_s_ = 0.0;
    support_ = initial.support;
    step_count_ = 0;
    t_since_exchange_s_ = 0.0;
    // {W} = {A} of the support foot; the other foot stands at its nominal place, 2β to the
    // λ side (the side the swing foot is on, types.h).
    feet_[FootIndex(support_)] = Pose2{Vec2(0.0, 0.0), 0.0};
    feet_[FootIndex(Other(support_))] =
        Pose2{Vec2(0.0, Lambda(support_) * 2.0 * spec_.gait.beta_m), 0.0};
    c_W_ = initial.com_A;
    v_W_ = initial.com_vel_A;
    pushes_.clear();
    status_ = SolverStatus::kOk;
    frozen_ = false;
    tick_saturated_ = false;
    closed_form_segments_ = 0;
    pivot_W_ = feet_[FootIndex(support_)].p_W;
    last_inputs_ = InputsFor(pivot_W_, Vec3(0.0, 0.0, 0.0));
    last_g_eff_mps2_ = spec_.gravity_mps2;
    if (solver_) {
      solver_->Restart(c_W_, v_W_, last_inputs_, /*continues=*/false);
      solver_inputs_ = last_inputs_;
      solver_->ZeroCounters();
    }
    UpdateTruth();
  }

  Feedback GetFeedback() override {
    const Pose2& a = feet_[FootIndex(support_)];
    Feedback fb;
    fb.t_s = t_s_;
    fb.support = support_;
    fb.step_count = step_count_;
    fb.com_A = a.ToLocal(c_W_);
    fb.com_vel_A = a.DirToLocal(v_W_);
    return fb;
  }

  void AddPush(const Push& push) override {
    if (!std::isfinite(push.t_start_s) || !std::isfinite(push.duration_s) ||
        push.duration_s < 0.0 || !AllFinite(push.force_W))
      throw InputError("lipm plant: a push needs a finite start, a finite duration >= 0 and a "
                       "finite force");
    pushes_.push_back(push);
  }

  void Advance(const StepCommand& command, double dt_s) override;

  const Truth& GetTruth() const override { return truth_; }

  PlantCounters Counters() const override {
    if (solver_) return solver_->Counters();
    PlantCounters c;
    c.integrator_steps = closed_form_segments_;
    return c;
  }

 private:
  // Pushes an episode may add before AddPush reallocates (AddPush is not on the hot path).
  static constexpr std::size_t kPushCapacity = 64;

  // g_eff = g − F_z/m: an upward push lowers the effective gravity.
  double GEff(const Vec3& force_W) const { return spec_.gravity_mps2 - force_W.z() / spec_.mass_kg; }

  lipm::SegmentInputs InputsFor(const Vec2& pivot_W, const Vec3& force_W) const {
    const double g_eff = GEff(force_W);
    lipm::SegmentInputs in;
    in.omega_sq = g_eff > 0.0 ? g_eff / spec_.com_height_m : 0.0;
    in.pivot_W = pivot_W;
    in.accel_W = Vec2(force_W.x(), force_W.y()) / spec_.mass_kg;
    return in;
  }

  // Sum of the pushes active over a segment without edges inside; judged at its midpoint so
  // that an edge on either end counts on the correct side.
  Vec3 PushForceW(double t_a, double t_b) const {
    const double t_mid = 0.5 * (t_a + t_b);
    Vec3 f(0.0, 0.0, 0.0);
    for (const Push& p : pushes_)
      if (p.t_start_s <= t_mid && t_mid < p.t_start_s + p.duration_s) f += p.force_W;
    return f;
  }

  // The earliest push edge in (t_after, t_before), or t_before.
  double NextPushEdge(double t_after, double t_before) const {
    double t = t_before;
    for (const Push& p : pushes_) {
      const double edges[2] = {p.t_start_s, p.t_start_s + p.duration_s};
      for (double e : edges)
        if (e > t_after && e < t) t = e;
    }
    return t;
  }

  bool CommandFinite(const StepCommand& c) const {
    return AllFinite(c.zmp_A) && AllFinite(c.step_A) && std::isfinite(c.step_yaw_rad) &&
           !std::isnan(c.time_to_touchdown_s) &&
           c.time_to_touchdown_s != -std::numeric_limits<double>::infinity();
  }

  void Exchange(const StepCommand& command) {
    const Pose2 old = feet_[FootIndex(support_)];
    support_ = Other(support_);
    feet_[FootIndex(support_)] =
        Pose2{old.ToWorld(command.step_A), old.yaw_rad + command.step_yaw_rad};
    ++step_count_;
    t_since_exchange_s_ = 0.0;
  }

  // Integrates (c_W_, v_W_) over one segment; false (and status set) on failure.
  bool IntegrateSegment(const lipm::SegmentInputs& in, double h_s) {
    if (solver_) {
      if (!in.SameAs(solver_inputs_)) {
        solver_->Restart(c_W_, v_W_, in, /*continues=*/true);
        solver_inputs_ = in;
      }
      if (!solver_->Integrate(h_s, &c_W_, &v_W_)) {
        status_ = SolverStatus::kFailure;
        return false;
      }
    } else {
      const lipm::AxisState x = lipm::PropagateForced({c_W_.x(), v_W_.x()}, in.pivot_W.x(),
                                                      in.accel_W.x(), in.omega_sq, h_s);
      const lipm::AxisState y = lipm::PropagateForced({c_W_.y(), v_W_.y()}, in.pivot_W.y(),
                                                      in.accel_W.y(), in.omega_sq, h_s);
      c_W_ = Vec2(x.x, y.x);
      v_W_ = Vec2(x.v, y.v);
      ++closed_form_segments_;
    }
    if (!AllFinite(c_W_) || !AllFinite(v_W_)) {
      status_ = SolverStatus::kNonFinite;
      return false;
    }
    return true;
  }

  void UpdateTruth() {
    const Pose2& a = feet_[FootIndex(support_)];
    const Pose2& swing = feet_[FootIndex(Other(support_))];
    Truth& t = truth_;
    t.t_s = t_s_;
    t.support = support_;
    t.step_count = step_count_;
    t.t_since_exchange_s = t_since_exchange_s_;
    t.feet[FootIndex(support_)] = FootTruth{a, true};
    t.feet[FootIndex(Other(support_))] = FootTruth{swing, false};
    t.com_W = Vec3(c_W_.x(), c_W_.y(), spec_.com_height_m);
    t.com_vel_W = Vec3(v_W_.x(), v_W_.y(), 0.0);
    t.omega0_radps = std::sqrt(spec_.gravity_mps2 / spec_.com_height_m);
    t.zmp_W = pivot_W_;
    t.g_eff_mps2 = last_g_eff_mps2_;
    t.zmp_valid = last_g_eff_mps2_ > 0.0;
    t.zmp_saturated = tick_saturated_;
    t.tilt_rad = std::atan((c_W_ - a.p_W).norm() / spec_.com_height_m);
    t.com_height_m = spec_.com_height_m;
    t.non_foot_contact = false;
    t.solver = status_;
  }

  RobotSpec spec_;
  LipmOptions options_;
  std::unique_ptr<lipm::SegmentIntegrator> solver_;  // null for "closed_form"
  lipm::SegmentInputs solver_inputs_;  // inputs the solver was last (re)started with

  double t_s_{0.0};
  Side support_{Side::kRight};
  std::int64_t step_count_{0};
  double t_since_exchange_s_{0.0};
  std::array<Pose2, 2> feet_{};  // [FootIndex]: support foot, and the swing foot's last stance
  Vec2 c_W_{0.0, 0.0};
  Vec2 v_W_{0.0, 0.0};
  std::vector<Push> pushes_;
  SolverStatus status_{SolverStatus::kOk};
  bool frozen_{false};             // divergence guard tripped
  bool tick_saturated_{false};     // a saturated pivot was applied during the last Advance
  std::int64_t closed_form_segments_{0};
  lipm::SegmentInputs last_inputs_;  // inputs of the last segment integrated
  Vec2 pivot_W_{0.0, 0.0};           // pivot in effect at t_s_ (the new ankle after an exchange)
  double last_g_eff_mps2_{0.0};
  Truth truth_;
};

void LipmPlant::Advance(const StepCommand& command, double dt_s) {
  if (!(std::isfinite(dt_s) && dt_s > 0.0))
    throw InputError("lipm plant: Advance needs a finite dt_s > 0");
  const double t_end = t_s_ + dt_s;
  tick_saturated_ = false;
  if (status_ != SolverStatus::kOk || frozen_) {
    t_s_ = t_end;
    UpdateTruth();
    return;
  }
  if (!CommandFinite(command)) {
    status_ = SolverStatus::kNonFinite;
    t_s_ = t_end;
    UpdateTruth();
    return;
  }
  if (command.support != support_)
    throw InputError(std::string("lipm plant: command computed for ") + SideName(command.support) +
                     " support while the " + SideName(support_) + " foot supports");

  const double tol = options_.event_time_tolerance_s;
  bool exchange_pending = command.time_to_touchdown_s <= dt_s + tol;
  double t_exchange = t_s_ + std::max(command.time_to_touchdown_s, 0.0);
  if (t_exchange > t_end - tol) t_exchange = t_end;

  const FootSpec& sole = spec_.foot;
  const Vec2 zmp_A(std::clamp(command.zmp_A.x(), sole.x_back(), sole.x_front()),
                   std::clamp(command.zmp_A.y(), sole.y_right(), sole.y_left()));
  bool pivot_saturated = zmp_A.x() != command.zmp_A.x() || zmp_A.y() != command.zmp_A.y();
  Vec2 pivot_W = feet_[FootIndex(support_)].ToWorld(zmp_A);

  while (true) {
    if (exchange_pending && t_exchange - t_s_ < tol) {
      Exchange(command);
      exchange_pending = false;
      pivot_W = feet_[FootIndex(support_)].p_W;
      pivot_saturated = false;
    }
    if (t_s_ >= t_end) break;
    double t_next = NextPushEdge(t_s_ + tol, exchange_pending ? t_exchange : t_end);
    if (t_end - t_next < tol) t_next = t_end;
    const Vec3 force_W = PushForceW(t_s_, t_next);
    last_inputs_ = InputsFor(pivot_W, force_W);
    last_g_eff_mps2_ = GEff(force_W);
    tick_saturated_ = tick_saturated_ || pivot_saturated;
    if (!IntegrateSegment(last_inputs_, t_next - t_s_)) break;
    t_since_exchange_s_ += t_next - t_s_;
    t_s_ = t_next;
    if ((c_W_ - feet_[FootIndex(support_)].p_W).norm() > options_.divergence_guard_m) {
      frozen_ = true;
      break;
    }
  }
  pivot_W_ = pivot_W;
  t_s_ = t_end;
  UpdateTruth();
}

}  // namespace

std::unique_ptr<Plant> MakeLipmPlant(const RobotSpec& spec, const LipmOptions& options) {
  options.Validate("lipm options");
  return std::make_unique<LipmPlant>(spec, options);
}

}  // namespace gaitproof
