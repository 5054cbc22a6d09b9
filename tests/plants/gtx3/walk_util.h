#pragma once
// Shared episode driver for the gtx3 walking tests: the unchanged controller in closed loop with
// the plant, and the figures the tests assert on (computed from Truth only).
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "control/controller.h"
#include "core/robot_spec.h"
#include "plants/gtx3/gtx3_plant.h"

namespace gtx3_test {

inline gaitproof::Gtx3RobotSpec Spec() {
  return gaitproof::LoadGtx3RobotSpec(std::string(GAITPROOF_SOURCE_DIR) + "/spec/robots/gtx3.yaml");
}

struct WalkResult {
  bool fell{false};
  double t_fall_s{-1.0};
  double min_cop_margin_m{1e9};   ///< signed distance of the COP to the support hull (+ inside)
  int cop_samples{0};
  std::vector<double> step_times_s;  ///< between support exchanges seen in the Feedback
  double mean_step_time_s{0.0};
  gaitproof::Vec3 com_start_W{0, 0, 0}, com_end_W{0, 0, 0};
  double yaw_start_rad{0.0}, yaw_end_rad{0.0};
  double t_measured_s{0.0};
  double max_solver{0};
  double max_fb_err_m{0.0};        ///< |Feedback COM − Truth COM| in {A}
};

/// Signed distance (+ inside) of p to the convex polygon pts (CCW hull computed here).
inline double SignedDistanceToHull(std::vector<gaitproof::Vec2> pts, const gaitproof::Vec2& p) {
  using gaitproof::Vec2;
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Vec2> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  double inside = 1e9, outside = 1e9;
  bool in = true;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const Vec2 a = h[i], b = h[(i + 1) % h.size()];
    const Vec2 e = b - a;
    const Vec2 n(e.y(), -e.x());
    const double s = n.normalized().dot(p - a);
    if (s > 0) in = false;
    inside = std::min(inside, -s);
    const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    outside = std::min(outside, (p - a - t * e).norm());
  }
  return in ? inside : -outside;
}

/// Runs `duration_s` of walking at `v`; measures speed and step times after `settle_s`.
inline WalkResult Walk(const gaitproof::VelocityCommand& v, double duration_s, double settle_s,
                       gaitproof::Plant* plant_in = nullptr, std::uint64_t seed = 1) {
  using namespace gaitproof;
  const Gtx3RobotSpec spec = Spec();
  std::unique_ptr<Plant> owned;
  Plant* plant = plant_in;
  if (!plant) {
    owned = MakeGtx3Plant(spec, GAITPROOF_SOURCE_DIR);
    plant = owned.get();
  }
  ControllerOptions opt;
  auto ctrl = MakeController(opt, spec);
  plant->Reset(ctrl->NominalStart(v), RandomStream(seed, 0, "plant"));
  Feedback fb = plant->GetFeedback();
  ctrl->Reset(fb, v);
  WalkResult r;
  const double dt = opt.period_s;
  std::int64_t last_steps = 0;
  double t_last_exchange = -1.0;
  int n_cycle_marks = 0;
  double t_start = 0.0;
  const int n = static_cast<int>(std::lround(duration_s / dt));
  for (int k = 0; k < n; ++k) {
    const StepCommand cmd = ctrl->Update(fb, v);
    plant->Advance(cmd, dt);
    fb = plant->GetFeedback();
    const Truth& tr = plant->GetTruth();
    r.max_solver = std::max(r.max_solver, static_cast<double>(static_cast<int>(tr.solver)));
    if (!r.fell && (tr.tilt_rad > 0.785 || tr.com_height_m < 0.6 * spec.com_height_m || tr.non_foot_contact ||
                    tr.solver != SolverStatus::kOk)) {
      r.fell = true;
      r.t_fall_s = tr.t_s;
    }
    if (r.fell) break;
    if (tr.zmp_valid) {
      std::vector<Vec2> pts;
      for (int f = 0; f < 2; ++f) {
        if (!tr.feet[static_cast<std::size_t>(f)].in_contact) continue;
        const Pose2& P = tr.feet[static_cast<std::size_t>(f)].pose;
        for (double x : {spec.foot.x_back(), spec.foot.x_front()})
          for (double y : {spec.foot.y_right(), spec.foot.y_left()}) pts.push_back(P.ToWorld(Vec2(x, y)));
      }
      if (pts.size() >= 4) {
        r.min_cop_margin_m = std::min(r.min_cop_margin_m, SignedDistanceToHull(pts, tr.zmp_W));
        ++r.cop_samples;
      }
    }
    // Estimator vs truth, in the truth frame of the estimator's support foot.
    const Pose2& sp = tr.feet[static_cast<std::size_t>(FootIndex(fb.support))].pose;
    const Vec2 c_true_A = sp.ToLocal(tr.com_W.head<2>());
    if (tr.t_s > settle_s) r.max_fb_err_m = std::max(r.max_fb_err_m, (c_true_A - fb.com_A).norm());
    if (fb.step_count != last_steps) {
      if (t_last_exchange >= settle_s) r.step_times_s.push_back(fb.t_s - t_last_exchange);
      t_last_exchange = fb.t_s;
      last_steps = fb.step_count;
      // Speed is measured between exchanges of the same support side (whole gait cycles),
      // so that the lateral sway does not enter it.
      if (fb.t_s >= settle_s) {
        const double yaw = 0.5 * (tr.feet[0].pose.yaw_rad + tr.feet[1].pose.yaw_rad);
        if (n_cycle_marks == 0) {
          r.com_start_W = tr.com_W;
          r.yaw_start_rad = yaw;
          t_start = tr.t_s;
        } else if (n_cycle_marks % 2 == 0) {
          r.com_end_W = tr.com_W;
          r.yaw_end_rad = yaw;
          r.t_measured_s = tr.t_s - t_start;
        }
        ++n_cycle_marks;
      }
    }
  }
  double sum = 0.0;
  for (double s : r.step_times_s) sum += s;
  r.mean_step_time_s = r.step_times_s.empty() ? 0.0 : sum / static_cast<double>(r.step_times_s.size());
  return r;
}

}  // namespace gtx3_test
