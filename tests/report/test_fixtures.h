#pragma once
// Purpose-built results databases for the report tests: synthetic episodes written with
// ResultStore::Create + Write, so that every count a test checks is known by construction.
#include <cmath>
#include <limits>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "store/store.h"

namespace gaitproof {
namespace testing {

/// A fresh, empty folder under the temp directory.
inline std::string FreshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "gaitproof_report_test" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

/// The resolved campaign a synthetic database claims to come from (shape of the manifest's
/// config), with an unknown extra key that readers must tolerate.
inline nlohmann::json SyntheticConfig(std::int64_t episodes, std::uint64_t seed,
                                      double fall_bound = 0.01, double zmp_bound = 0.01) {
  return {
      {"name", "synthetic"},
      {"description", "purpose-built campaign for the report tests"},
      {"plant", "lipm"},
      {"plant_options", nlohmann::json::object()},
      {"robot",
       {{"name", "gtx3"},
        {"mass_kg", 4.8},
        {"com_height_m", 0.256},
        {"foot", {{"length_m", 0.14}, {"width_m", 0.08}, {"ankle_forward_of_centre_m", 0.01}}},
        {"gait", {{"step_time_s", 0.8}, {"beta_m", 0.05}}},
        {"limits", {{"zmp_x_m", {-0.03, 0.03}}, {"zmp_y_m", {-0.015, 0.015}}}}}},
      {"controller", {{"kind", "capture_step"}, {"period_s", 0.008}}},
      {"gait", {{{"until_s", 20.0}, {"vx_mps", 0.0625}, {"vy_mps", 0.0}, {"vyaw_radps", 0.0}}}},
      {"duration_s", 20.0},
      {"episodes", episodes},
      {"seed", seed},
      {"requirements",
       {{"confidence", 0.95},
        {"requirements",
         {{{"id", "ZMP-01"}, {"monitor", "zmp_in_support_polygon"}, {"safety_margin_m", 0.005},
           {"max_failure_probability", zmp_bound}},
          {{"id", "FALL-01"}, {"monitor", "fall"}, {"max_failure_probability", fall_bound}}}}}},
      {"faults",
       {{{"channel", "push.com"},
         {"trigger", {{"every", "gait_cycle"}, {"from_s", 4.8}}},
         {"force_N", {{"x", {{"uniform", {-20, 20}}}}, {"y", {{"uniform", {-20, 20}}}}}},
         {"duration_s", 0.1}}}},
      {"a_key_from_the_future", {{"anything", 1}}},
  };
}

/// The push of episode i: impulse 0.05·(1 + i mod 40) N·s (0.05 … 2.0), direction 37·i mod 360
/// degrees, phase (i mod 10)/10 + 0.05, 0.1 s long, at t = 5.0 s during right support.
inline PushRecord SyntheticPush(std::int64_t i) {
  const double impulse = 0.05 * static_cast<double>(1 + i % 40);
  const double theta = static_cast<double>((37 * i) % 360) * 3.14159265358979323846 / 180.0;
  const double force = impulse / 0.1;
  PushRecord p;
  p.t_s = 5.0;
  p.duration_s = 0.1;
  p.force_N = {force * std::cos(theta), force * std::sin(theta), 0.0};
  p.impulse_Ns = impulse;
  p.support = "right";
  p.phase = static_cast<double>(i % 10) / 10.0 + 0.05;
  p.step = 6;
  return p;
}

/// Episode i of a synthetic campaign; `fell` and `zmp_fails` decide its verdicts.
inline EpisodeResult SyntheticEpisode(std::int64_t i, std::uint64_t seed, bool fell,
                                      bool zmp_fails, EpisodeStatus status = EpisodeStatus::kOk) {
  EpisodeResult r;
  r.index = i;
  r.seed = seed;
  r.params.drawn = true;
  r.params.pushes = {SyntheticPush(i)};
  r.status = status;
  r.fell = fell;
  r.steps = fell ? 7 : 25;
  r.sim_time_s = fell ? 5.5 : 20.0;
  r.terminated_early = fell;
  if (fell) {
    r.t_fall_s = 5.5;
    r.fall_reason = "icp_divergence";
  }
  const double impulse = 0.05 * static_cast<double>(1 + i % 40);
  Verdict z;
  z.requirement_id = "ZMP-01";
  z.monitor = "zmp_in_support_polygon";
  z.unit = "m";
  z.worst_margin = zmp_fails ? -0.001 * (1.0 + static_cast<double>(i % 7)) : 0.025 - 0.01 * impulse;
  z.passed = !zmp_fails;
  z.t_worst_s = 5.1;
  if (zmp_fails) z.first_violation_s = 5.05 + 0.01 * static_cast<double>(i % 5);
  z.char_scale = 0.04;
  z.n_samples = 2500;
  Verdict f;
  f.requirement_id = "FALL-01";
  f.monitor = "fall";
  f.unit = "rad";
  f.worst_margin = fell ? -0.2 : 0.6 - 0.1 * impulse;
  f.passed = !fell;
  f.t_worst_s = fell ? 5.5 : 5.2;
  if (fell) {
    f.first_violation_s = 5.5;
    f.reason = "icp_divergence";
  }
  f.char_scale = 0.785398;
  f.n_samples = 2500;
  r.verdicts = {z, f};
  return r;
}

/// Writes a database of `episodes` synthetic episodes into `dir`/results.db.
inline std::string BuildDb(const std::string& dir, std::int64_t episodes, std::uint64_t seed,
                           const std::function<bool(std::int64_t)>& fell,
                           const std::function<bool(std::int64_t)>& zmp_fails,
                           nlohmann::json config = nullptr,
                           const std::function<void(EpisodeResult*)>& edit = nullptr) {
  Manifest m;
  m.campaign_name = "synthetic";
  m.config = config.is_null() ? SyntheticConfig(episodes, seed) : config;
  m.config_hash = "hash-" + std::to_string(seed);
  m.code_version = "test";
  m.provenance = {{"generator", "report test fixture"}};
  m.episodes = episodes;
  m.seed = seed;
  m.created_utc = "2025-01-01T00:00:00Z";
  const std::string path = (std::filesystem::path(dir) / "results.db").string();
  std::filesystem::remove(path);
  auto store = ResultStore::Create(path, m);
  std::vector<EpisodeResult> batch;
  for (std::int64_t i = 0; i < episodes; ++i) {
    batch.push_back(SyntheticEpisode(i, seed, fell(i), zmp_fails(i)));
    if (edit) edit(&batch.back());
    if (batch.size() == 500) {
      store->Write(batch);
      batch.clear();
    }
  }
  if (!batch.empty()) store->Write(batch);
  return path;
}

}  // namespace testing
}  // namespace gaitproof

#include "store/trace.h"

namespace gaitproof {
namespace testing {

/// A walking-like trace with every column the episode loop writes (store/trace.h): steps of
/// 0.8 s alternating ±0.05 m laterally and 0.05 m forward, a COM swaying between the feet, a
/// capture point leading it, and a push on [5.0, 5.1) s; if `t_fall_s` > 0 the trace ends there
/// with the COM drifting away.
inline Trace SyntheticTrace(double t_fall_s = 0.0) {
  Trace tr;
  tr.columns = {"t", "lambda", "t_step", "T_nominal_remaining", "est_cx", "est_vx", "est_cy",
                "est_vy", "y_offset", "dT", "L_y", "x_offset", "L_x", "true_cx", "true_vx",
                "true_cy", "true_vy", "zmp_x", "zmp_y", "cp_x", "cp_y", "step_count", "foot_x_W",
                "foot_y_W", "foot_yaw_W", "com_x_W", "com_y_W", "zmp_x_W", "zmp_y_W", "cp_x_W",
                "cp_y_W", "push_x_N", "push_y_N", "push_z_N", "margin_ZMP-01", "margin_FALL-01"};
  const double dt = 0.008, T = 0.8, pi = 3.14159265358979323846;
  const double end = t_fall_s > 0.0 ? t_fall_s : 20.0;
  for (int k = 0; k * dt < end; ++k) {
    const double t = k * dt;
    const int step = static_cast<int>(t / T);
    const double lambda = step % 2 == 0 ? 1.0 : -1.0;
    const double foot_x = 0.05 * step, foot_y = -0.05 * lambda;
    const double cx = 0.0625 * t;
    double cy = 0.04 * std::cos(pi * (t - step * T) / T) * (-lambda);
    if (t_fall_s > 0.0 && t > 5.0) cy += 0.3 * (t - 5.0) * (t - 5.0);
    const double vy = 0.04 * pi / T * std::sin(pi * (t - step * T) / T) * lambda;
    const double cpx = cx + 0.0625 / 6.19, cpy = cy + vy / 6.19;
    const bool push = t >= 5.0 && t < 5.1;
    const double zx = foot_x + 0.005 * std::sin(7.0 * t), zy = foot_y + 0.003 * lambda;
    tr.rows.push_back({t, lambda, t - step * T, T - (t - step * T), cx - foot_x, 0.0625,
                       cy - foot_y, vy, 0.0, T - (t - step * T), 0.1 * lambda, 0.0, 0.05,
                       cx - foot_x, 0.0625, cy - foot_y, vy, zx - foot_x, zy - foot_y,
                       cpx - foot_x, cpy - foot_y, static_cast<double>(step), foot_x, foot_y,
                       0.0, cx, cy, zx, zy, cpx, cpy, push ? 8.0 : 0.0, push ? 12.0 : 0.0, 0.0,
                       // ZMP-01 (m): dips below 0 during the push, undefined for 40 ms after it.
                       t >= 5.1 && t < 5.14 ? std::numeric_limits<double>::quiet_NaN()
                                            : (push ? -0.004 : 0.02 + 0.01 * std::sin(7.0 * t)),
                       0.6 - 0.01 * t});  // FALL-01 (rad): not drawn with the metre margins
  }
  return tr;
}

}  // namespace testing
}  // namespace gaitproof
