#include "report/report.h"

#include "report/completeness.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "core/config.h"
#include "core/error.h"
#include "core/robot_spec.h"
#include "report/baseline.h"
#include "report/certify.h"
#include "report/io.h"
#include "report/replay_page.h"
#include "report/summary.h"
#include "report/envelope_report.h"
#include "report/falsify_report.h"
#include "report/svg.h"
#include "report/sweep_report.h"

namespace gaitproof {

namespace {

constexpr const char* kComColor = "#1f77b4";
constexpr const char* kCpColor = "#ff7f0e";
constexpr const char* kZmpColor = "#2ca02c";
constexpr const char* kFootColor = "#7f7f7f";
constexpr const char* kFallColor = "#d62728";
constexpr const char* kPushColor = "#9467bd";
constexpr const char* kPassColor = "#4c78a8";
/// Trace figures draw at most this many points per series; longer traces are strided.
constexpr std::size_t kMaxTracePoints = 2000;
/// Failure-map crosses drawn at most (the cell colours still count every push).
constexpr std::size_t kMaxFallMarkers = 5000;

std::string Esc(const std::string& s) { return XmlEscape(s); }

std::string Pct(double f) { return FormatF(100.0 * f, 1) + " %"; }

std::string Figure(const std::string& svg, const std::string& caption) {
  return "<figure>" + svg + "<figcaption>" + caption + "</figcaption></figure>\n";
}

std::string ConfidenceText(double c) { return FormatG(100.0 * c, 4) + " %"; }

// ---------------------------------------------------------------------------------------------
// Survival against impulse.

std::string SurvivalFigure(const CampaignAnalysis& a) {
  const auto edges = ChooseImpulseEdges(a);
  const auto bins = CountImpulseBins(a, edges);
  const double top = edges.empty() ? 1.0 : edges.back();
  SvgPlot p("Survival against push impulse", {0.0, top, "push impulse |J| = |F|·Δt (N·s)"},
            {0.0, 105.0, "episodes surviving the bin's pushes (%)"}, 620, 360);
  std::vector<double> xc, rate, lo, hi;
  for (const auto& b : bins) {
    if (b.n == 0) continue;
    xc.push_back(0.5 * (b.lo_Ns + b.hi_Ns));
    rate.push_back(100.0 * static_cast<double>(b.n - b.k) / static_cast<double>(b.n));
    lo.push_back(100.0 * b.survival_interval.lo);
    hi.push_back(100.0 * b.survival_interval.hi);
  }
  p.Band(xc, lo, hi, kPassColor, ConfidenceText(a.confidence) + " Clopper-Pearson interval");
  p.Line(xc, rate, kPassColor, "survival rate");
  p.Points(xc, rate, kPassColor);
  for (const auto& b : bins) {
    p.Rect(b.lo_Ns, 0.0, b.hi_Ns, 1.5, b.n ? "#bbbbbb" : "#eeeeee", "#ffffff",
           "[" + FormatG(b.lo_Ns, 3) + ", " + FormatG(b.hi_Ns, 3) + ") N·s: " +
               std::to_string(b.n - b.k) + " of " + std::to_string(b.n) + " survive");
    if (b.n) p.Label(0.5 * (b.lo_Ns + b.hi_Ns), 3.0, "n=" + std::to_string(b.n), 9);
  }
  if (bins.empty()) p.Note("no push was applied in this campaign");
  else p.Note("bins count episodes; n = episodes with a push in the bin");
  std::ostringstream cap;
  cap << "An episode is in a bin when it received a push with impulse in the bin; it fails there "
         "when its fall is attributed to such a push (the last push that started before the "
         "fall). Band: two-sided exact Clopper-Pearson interval at "
      << ConfidenceText(a.confidence) << ". ";
  if (a.unattributed_falls)
    cap << a.unattributed_falls << " falls had no push before them and are not in any bin. ";
  return Figure(p.Render(), cap.str());
}

// ---------------------------------------------------------------------------------------------
// Failure map by push direction and gait phase.

std::string FailureMaps(const CampaignAnalysis& a) {
  constexpr int kDirBins = 12;  // 30° each
  double phase_top = 1.0;
  std::set<std::string> sides;
  for (const auto& e : a.episodes)
    for (const auto& p : e.pushes) {
      sides.insert(p.support);
      if (std::isfinite(p.phase)) phase_top = std::max(phase_top, p.phase);
    }
  phase_top = std::ceil(phase_top * 10.0 - 1e-9) / 10.0;
  const int phase_bins = std::max(1, static_cast<int>(std::lround(phase_top * 10.0)));
  if (sides.empty()) sides.insert("right");

  std::string out;
  for (const auto& side : sides) {
    std::vector<std::int64_t> n(static_cast<std::size_t>(kDirBins * phase_bins), 0);
    std::vector<std::int64_t> k(n.size(), 0);
    std::vector<double> fx, fy;
    std::int64_t no_phase = 0;
    for (const auto& e : a.episodes) {
      for (std::size_t i = 0; i < e.pushes.size(); ++i) {
        const AppliedPush& p = e.pushes[i];
        if (p.support != side) continue;
        if (e.fell && e.t_fall_s && p.t_s >= *e.t_fall_s) continue;
        if (!std::isfinite(p.phase)) {
          ++no_phase;
          continue;
        }
        const int di = std::min(kDirBins - 1, static_cast<int>(p.direction_deg / 30.0));
        const int pi = std::min(phase_bins - 1, std::max(0, static_cast<int>(p.phase * 10.0)));
        const auto cell = static_cast<std::size_t>(pi * kDirBins + di);
        ++n[cell];
        if (e.fall_push && *e.fall_push == i) {
          ++k[cell];
          if (fx.size() < kMaxFallMarkers) {
            fx.push_back(p.direction_deg);
            fy.push_back(p.phase);
          }
        }
      }
    }
    const std::string side_name = side.empty() ? "unknown" : side;
    SvgPlot plot("Failure map, " + side_name + " support: falls per push",
                 {0.0, 360.0, "push direction atan2(F_y, F_x) in the ground plane (deg; 0 = +x forward, 90 = +y left)"},
                 {0.0, phase_top, "gait phase at the push, t since exchange / T_step (1)"}, 620, 380);
    for (int pi = 0; pi < phase_bins; ++pi)
      for (int di = 0; di < kDirBins; ++di) {
        const auto cell = static_cast<std::size_t>(pi * kDirBins + di);
        const double frac = n[cell] ? static_cast<double>(k[cell]) / static_cast<double>(n[cell]) : 0.0;
        const std::string hover = "direction " + std::to_string(30 * di) + "–" +
                                  std::to_string(30 * di + 30) + " deg, phase " +
                                  FormatF(0.1 * pi, 1) + "–" + FormatF(0.1 * (pi + 1), 1) + ": " +
                                  std::to_string(k[cell]) + " falls / " +
                                  std::to_string(n[cell]) + " pushes";
        plot.Rect(30.0 * di, 0.1 * pi, 30.0 * (di + 1), 0.1 * (pi + 1),
                  n[cell] ? RampColor(frac) : "#e8e8e8", "#ffffff", hover);
      }
    plot.Crosses(fx, fy, "#000000", "push a fall is attributed to");
    plot.Legend("cell: falls / pushes (white 0 → red 1)", RampColor(1.0), "band");
    plot.Legend("no push", "#e8e8e8", "band");
    std::ostringstream cap;
    cap << "Pushes received during " << side_name
        << " support, binned by direction (30°) and gait phase (0.1). Cell colour: the fraction "
           "of pushes in the cell that the episode's fall is attributed to; hover a cell for its "
           "counts. Crosses: the attributed pushes. Force in the world frame.";
    if (no_phase) cap << " " << no_phase << " pushes without a recorded phase are not shown.";
    out += Figure(plot.Render(), cap.str());
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Margin histograms.

std::string MarginHistogram(const CampaignAnalysis& a, std::size_t j) {
  const RequirementSummary& r = a.requirements[j];
  std::vector<double> m;
  std::int64_t not_finite = 0;
  for (const auto& e : a.episodes) {
    const auto& o = e.outcomes[j];
    if (o.present && std::isfinite(o.worst_margin)) m.push_back(o.worst_margin);
    else ++not_finite;
  }
  const std::string unit = r.unit.empty() ? "1" : r.unit;
  double lo = 0.0, hi = 0.0;
  ExpandToFit(m, &lo, &hi, 0.0);
  lo = std::min(lo, 0.0);
  hi = std::max(hi, 0.0);
  constexpr int kBins = 30;
  const double w = (hi - lo) / kBins;
  // Align the bins so that 0 is an edge: a bar is then all-pass or all-fail.
  const double start = std::floor(lo / w) * w;
  const int count = static_cast<int>(std::ceil((hi - start) / w - 1e-9)) + 1;
  std::vector<std::int64_t> h(static_cast<std::size_t>(count), 0);
  for (double v : m) {
    const int b = std::min(count - 1, std::max(0, static_cast<int>(std::floor((v - start) / w))));
    ++h[static_cast<std::size_t>(b)];
  }
  std::int64_t peak = 1;
  for (auto c : h) peak = std::max(peak, c);
  SvgPlot p("Worst margin of " + r.target.id + " (" + r.target.monitor + ")",
            {start, start + w * count, "worst margin of " + r.target.id + " over the episode (" + unit + ")"},
            {0.0, 1.08 * static_cast<double>(peak), "episodes (count)"}, 620, 320);
  for (int b = 0; b < count; ++b) {
    const double x0 = start + w * b;
    const auto c = h[static_cast<std::size_t>(b)];
    if (!c) continue;
    p.Rect(x0, 0.0, x0 + w, static_cast<double>(c), x0 + 0.5 * w < 0.0 ? kFallColor : kPassColor,
           "#ffffff", "[" + FormatG(x0, 3) + ", " + FormatG(x0 + w, 3) + ") " + unit + ": " +
                          std::to_string(c) + " episodes");
  }
  p.Legend("satisfied (margin ≥ 0)", kPassColor, "band");
  p.Legend("violated (margin < 0)", kFallColor, "band");
  p.VLine(0.0, "#000000", "margin 0", "4 3");
  if (not_finite) p.Note(std::to_string(not_finite) + " episodes without a finite margin not shown");
  std::ostringstream cap;
  cap << r.target.id << ": " << r.k << " of " << r.n << " episodes fail";
  if (r.worst_episode)
    cap << "; the worst margin " << FormatG(r.worst_margin, 4) << " " << Esc(unit) << " is episode "
        << *r.worst_episode << " at t = " << FormatG(r.t_worst_s, 4) << " s";
  cap << ". Margins stay in the requirement's own unit (docs/monitors.md §4: no mixing of scales).";
  return Figure(p.Render(), cap.str());
}

// ---------------------------------------------------------------------------------------------
// The worst episode's trace.


std::vector<double> Strided(const std::vector<double>& v, std::size_t stride) {
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); i += stride) out.push_back(v[i]);
  if (!v.empty() && (v.size() - 1) % stride != 0) out.push_back(v.back());
  return out;
}

/// Like Strided, but each kept point is the minimum of the defined (non-NaN) samples it stands
/// for, so that a margin's dips survive the thinning; NaN where all of them are undefined.
std::vector<double> StridedMin(const std::vector<double>& v, std::size_t stride) {
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); i += stride) {
    double lo = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t k = i; k < std::min(v.size(), i + stride); ++k)
      if (!std::isnan(v[k]) && (std::isnan(lo) || v[k] < lo)) lo = v[k];
    out.push_back(lo);
  }
  if (!v.empty() && (v.size() - 1) % stride != 0) out.push_back(v.back());
  return out;
}

/// Push intervals [t0, t1) where the traced push force is non-zero.
std::vector<std::pair<double, double>> PushIntervals(const Trace& tr) {
  std::vector<std::pair<double, double>> out;
  const auto t = tr.Values("t");
  const auto px = tr.Values("push_x_N"), py = tr.Values("push_y_N"), pz = tr.Values("push_z_N");
  bool on = false;
  double t0 = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const bool active = px[i] != 0.0 || py[i] != 0.0 || pz[i] != 0.0;
    if (active && !on) t0 = t[i];
    if (!active && on) out.emplace_back(t0, t[i]);
    on = active;
  }
  if (on && !t.empty()) out.emplace_back(t0, t.back());
  return out;
}

std::string TraceFigures(const CampaignAnalysis& a, const EpisodeDigest& e, const Trace& tr) {
  const auto t = tr.Values("t");
  if (t.empty()) return "<p class=\"note\">The replayed trace has no rows.</p>\n";
  const std::size_t stride = std::max<std::size_t>(1, (t.size() + kMaxTracePoints - 1) / kMaxTracePoints);
  const auto ts = Strided(t, stride);
  const auto com_x = Strided(tr.Values("com_x_W"), stride), com_y = Strided(tr.Values("com_y_W"), stride);
  const auto cp_x = Strided(tr.Values("cp_x_W"), stride), cp_y = Strided(tr.Values("cp_y_W"), stride);
  const auto zmp_x = Strided(tr.Values("zmp_x_W"), stride), zmp_y = Strided(tr.Values("zmp_y_W"), stride);
  const auto fx = tr.Values("foot_x_W"), fy = tr.Values("foot_y_W"), fyaw = tr.Values("foot_yaw_W");
  const auto pushes = PushIntervals(tr);
  std::string out;

  // Ground plane, equal scales.
  const FootSpec& foot = a.campaign.foot;  // robot.foot as the run had it
  std::vector<std::vector<double>> soles_x, soles_y;
  std::vector<double> ankles_x, ankles_y;
  for (std::size_t i = 0; i < fx.size(); ++i) {
    if (i > 0 && fx[i] == fx[i - 1] && fy[i] == fy[i - 1] && fyaw[i] == fyaw[i - 1]) continue;
    ankles_x.push_back(fx[i]);
    ankles_y.push_back(fy[i]);
    const double xb = -0.5 * foot.length_m - foot.ankle_forward_of_centre_m;
    const double xf = 0.5 * foot.length_m - foot.ankle_forward_of_centre_m;
    const double yr = -0.5 * foot.width_m, yl = 0.5 * foot.width_m;
    const double c = std::cos(fyaw[i]), s = std::sin(fyaw[i]);
    std::vector<double> sx, sy;
    for (const auto& [lx, ly] : std::vector<std::pair<double, double>>{{xb, yr}, {xf, yr}, {xf, yl}, {xb, yl}}) {
      sx.push_back(fx[i] + c * lx - s * ly);
      sy.push_back(fy[i] + s * lx + c * ly);
    }
    soles_x.push_back(sx);
    soles_y.push_back(sy);
  }
  std::vector<double> all_x = com_x, all_y = com_y;
  for (const auto* v : {&cp_x, &zmp_x}) all_x.insert(all_x.end(), v->begin(), v->end());
  for (const auto* v : {&cp_y, &zmp_y}) all_y.insert(all_y.end(), v->begin(), v->end());
  for (const auto& v : soles_x) all_x.insert(all_x.end(), v.begin(), v.end());
  for (const auto& v : soles_y) all_y.insert(all_y.end(), v.begin(), v.end());
  double x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0;
  ExpandToFit(all_x, &x0, &x1);
  ExpandToFit(all_y, &y0, &y1);
  SvgPlot ground("Episode " + std::to_string(e.index) + " in the ground plane",
                 {x0, x1, "x in the world frame {W} (m)"}, {y0, y1, "y in the world frame {W} (m)"},
                 900, 420);
  ground.EqualAspect();
  for (std::size_t i = 0; i < soles_x.size(); ++i)
    ground.Polygon(soles_x[i], soles_y[i], "#dddddd", kFootColor, "support foot sole", 0.6);
  ground.Points(ankles_x, ankles_y, kFootColor, "foothold (ankle)", 2.5);
  ground.Line(zmp_x, zmp_y, kZmpColor, "ZMP", 1.2);
  ground.Line(com_x, com_y, kComColor, "COM", 1.8);
  ground.Line(cp_x, cp_y, kCpColor, "capture point", 1.4, "5 3");
  if (e.fell && e.t_fall_s) {
    // Mark where the COM was at the fall.
    std::size_t at = 0;
    while (at + 1 < ts.size() && ts[at + 1] <= *e.t_fall_s) ++at;
    ground.Crosses({com_x[at]}, {com_y[at]}, kFallColor, "COM at the fall", 6.0);
  }
  out += Figure(ground.Render(),
                "COM, capture point ξ = c + ċ/ω0 and ZMP in the world frame, with the support-foot "
                "soles at each foothold (equal scales on both axes).");

  // Against time, lateral and sagittal; the axis reaches past the fall so that its line shows.
  double t_end = std::max(ts.back(), ts.front() + 1e-3);
  if (e.fell && e.t_fall_s) t_end = std::max(t_end, *e.t_fall_s);
  t_end += 0.01 * (t_end - ts.front());
  for (const auto& axis : {std::make_pair(std::string("y"), std::string("lateral")),
                           std::make_pair(std::string("x"), std::string("sagittal"))}) {
    const bool lat = axis.first == "y";
    const auto& c = lat ? com_y : com_x;
    const auto& cp = lat ? cp_y : cp_x;
    const auto& z = lat ? zmp_y : zmp_x;
    std::vector<double> vals = c;
    vals.insert(vals.end(), cp.begin(), cp.end());
    vals.insert(vals.end(), z.begin(), z.end());
    double v0 = 0.0, v1 = 0.0;
    ExpandToFit(vals, &v0, &v1);
    SvgPlot p("Episode " + std::to_string(e.index) + ", " + axis.second + " (" + axis.first + ") against time",
              {ts.front(), t_end, "time t (s)"},
              {v0, v1, axis.first + " in the world frame {W} (m)"}, 900, 300);
    for (const auto& [p0, p1] : pushes) p.Rect(p0, v0, p1, v1, kPushColor, "none", "push", 0.18);
    if (!pushes.empty()) p.Legend("push active", kPushColor, "band");
    p.Line(ts, z, kZmpColor, "ZMP", 1.0);
    p.Line(ts, c, kComColor, "COM", 1.8);
    p.Line(ts, cp, kCpColor, "capture point", 1.4, "5 3");
    if (e.fell && e.t_fall_s) p.VLine(*e.t_fall_s, kFallColor, "fall (t_fall)", "");
    out += Figure(p.Render(), "The " + axis.second + " world coordinate of COM, capture point and ZMP; "
                              "shaded: pushes; red line: the latched fall time.");
  }

  // The requirement margins in metres, tick by tick (the trace's margin_<id> columns).
  static const char* kMarginColors[] = {"#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#17becf"};
  std::vector<std::pair<std::string, std::vector<double>>> margins;
  for (const RequirementSummary& r : a.requirements) {
    const std::string col = "margin_" + r.target.id;
    if (r.unit != "m" || std::find(tr.columns.begin(), tr.columns.end(), col) == tr.columns.end()) continue;
    margins.emplace_back(r.target.id, StridedMin(tr.Values(col), stride));
  }
  if (!margins.empty()) {
    std::vector<double> vals{0.0};
    for (const auto& m : margins)
      for (double x : m.second)
        if (std::isfinite(x)) vals.push_back(x);
    double v0 = 0.0, v1 = 0.0;
    ExpandToFit(vals, &v0, &v1);
    SvgPlot p("Episode " + std::to_string(e.index) + ", requirement margins against time",
              {ts.front(), t_end, "time t (s)"}, {v0, v1, "margin (m), negative = violated"}, 900, 300);
    for (const auto& [p0, p1] : pushes) p.Rect(p0, v0, p1, v1, kPushColor, "none", "push", 0.18);
    if (!pushes.empty()) p.Legend("push active", kPushColor, "band");
    p.HLine(0.0, "#b00020");
    for (std::size_t i = 0; i < margins.size(); ++i) {
      // NaN (undefined) samples break the line: draw the defined runs.
      const auto& m = margins[i].second;
      const std::string color = kMarginColors[i % (sizeof(kMarginColors) / sizeof(*kMarginColors))];
      std::vector<double> rx, ry;
      bool legend = true;
      auto flush = [&]() {
        if (rx.empty()) return;
        p.Line(rx, ry, color, legend ? margins[i].first : "", 1.2);
        legend = false;
        rx.clear();
        ry.clear();
      };
      for (std::size_t k = 0; k < m.size(); ++k) {
        if (std::isfinite(m[k])) {
          rx.push_back(ts[k]);
          ry.push_back(m[k]);
        } else {
          flush();
        }
      }
      flush();
    }
    if (e.fell && e.t_fall_s) p.VLine(*e.t_fall_s, kFallColor, "fall (t_fall)", "");
    out += Figure(p.Render(), "Each metre-valued requirement's margin at every control tick (the minimum "
                              "over each plotted interval); below the red line the requirement is "
                              "violated. Gaps: no defined margin (no support).");
  }
  return out;
}

std::string PushTable(const EpisodeDigest& e) {
  if (e.pushes.empty()) return "<p>No push was applied in this episode.</p>\n";
  std::ostringstream os;
  os << "<table><tr><th>push</th><th>t (s)</th><th>Δt (s)</th><th>F (N) x, y, z</th>"
        "<th>|J| (N·s)</th><th>direction (deg)</th><th>phase (1)</th><th>support</th><th></th></tr>\n";
  for (std::size_t i = 0; i < e.pushes.size(); ++i) {
    const auto& p = e.pushes[i];
    os << "<tr><td>" << i << "</td><td>" << FormatG(p.t_s, 5) << "</td><td>" << FormatG(p.duration_s, 3)
       << "</td><td>" << FormatG(p.force_N[0], 3) << ", " << FormatG(p.force_N[1], 3) << ", "
       << FormatG(p.force_N[2], 3) << "</td><td>" << FormatG(p.impulse_Ns, 3) << "</td><td>"
       << FormatF(p.direction_deg, 1) << "</td><td>" << (std::isfinite(p.phase) ? FormatF(p.phase, 3) : "—")
       << "</td><td>" << Esc(p.support) << "</td><td>"
       << (e.fall_push && *e.fall_push == i ? "<b>fall attributed to this push</b>" : "")
       << "</td></tr>\n";
  }
  os << "</table>\n";
  return os.str();
}

std::string ReplayCommand(const std::string& db, std::int64_t i) {
  return "gaitproof replay " + db + " --episode " + std::to_string(i) + " --trace episode_" +
         std::to_string(i) + ".csv";
}


/// The certification's overall decision, in words.
std::string CertificationText(const CampaignAnalysis& a) {
  std::int64_t fails = 0, open = 0;
  for (const auto& r : a.requirements) {
    fails += r.decision == stats::Decision::kFails;
    open += r.decision == stats::Decision::kInconclusive || !r.decision;
  }
  switch (CertificationDecision(a)) {
    case stats::Decision::kMeets:
      return "<span class=\"pass\">CERTIFIED</span>: every requirement meets its bound.";
    case stats::Decision::kFails:
      return "<span class=\"fail\">NOT CERTIFIED</span>: " + std::to_string(fails) + " of " +
             std::to_string(a.requirements.size()) + " requirements are shown to exceed their bound.";
    case stats::Decision::kInconclusive: break;
  }
  return "<span class=\"open\">NOT YET DECIDED</span>: " + std::to_string(open) + " of " +
         std::to_string(a.requirements.size()) +
         " requirements neither meet nor are shown to exceed their bound; more episodes would decide.";
}

std::string VerdictHtml(const RequirementSummary& r) {
  if (!r.decision) return "no bound";
  switch (*r.decision) {
    case stats::Decision::kMeets: return "<span class=\"pass\">meets</span>";
    case stats::Decision::kFails: return "<span class=\"fail\">FAILS</span>";
    case stats::Decision::kInconclusive: break;
  }
  return "<span class=\"open\">inconclusive</span>";
}

}  // namespace

/// Every fallen episode, the first kMaxLinkedFalls linked to their replay pages.
std::string FallList(const CampaignAnalysis& a, ReplayLinks* links) {
  std::ostringstream h;
  h << "<p>Every fall (episode, time): ";
  std::size_t n = 0;
  for (const EpisodeDigest& e : a.episodes) {
    if (!e.fell) continue;
    const std::string text = std::to_string(e.index) + (e.t_fall_s ? " (" + FormatG(*e.t_fall_s, 4) + " s)" : "");
    h << (n ? ", " : "") << (links && n < kMaxLinkedFalls ? links->Link(e.index, text) : text);
    ++n;
  }
  h << ".";
  if (links && n > kMaxLinkedFalls)
    h << " The first " << kMaxLinkedFalls << " link their replay pages; <code>gaitproof replay DB --episode I --html FILE"
      << "</code> makes any other.";
  h << "</p>\n";
  return h.str();
}

std::string ReportHtml(const CampaignAnalysis& a, const WorstTrace& worst, ReplayLinks* links, const std::string& page_dir) {
  const auto& m = a.manifest;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>gaitproof report: "
    << Esc(m.campaign_name) << "</title>\n<style>" << PageCss() << "</style></head><body>\n";
  h << "<h1>gaitproof report: " << Esc(m.campaign_name) << "</h1>\n";
  if (!a.campaign.description.empty()) h << "<p>" << Esc(a.campaign.description) << "</p>\n";

  h << "<h2>Certification</h2>\n<p class=\"verdict\">" << CertificationText(a) << "</p>\n";
  h << "<p>Exact one-sided Clopper-Pearson lower and upper bounds p_L, p_U on each failure "
       "probability at "
    << ConfidenceText(a.confidence) << " confidence each (requirements from " << Esc(a.requirements_origin)
    << "): <b>meets</b> when p_U ≤ allowed, <b>FAILS</b> when p_L > allowed (shown to exceed it), "
       "<b>inconclusive</b> when neither (more episodes would decide). An episode without a verdict for a "
       "requirement counts as a failure of it.</p>\n";
  h << "<table><tr><th>requirement</th><th>monitor</th><th>k / n</th><th>p_L</th><th>p_U</th><th>allowed</th>"
       "<th>verdict</th><th>further failure-free episodes needed</th><th>worst margin</th>"
       "<th>worst episode</th><th>first violation: earliest (episode) / median</th></tr>\n";
  for (const auto& r : a.requirements) {
    h << "<tr><td>" << Esc(r.target.id) << "</td><td>" << Esc(r.target.monitor) << "</td><td>" << r.k
      << " / " << r.n << (r.missing ? " (" + std::to_string(r.missing) + " without verdict)" : "")
      << "</td><td>" << FormatProbability(r.lower_bound) << "</td><td>" << FormatProbability(r.upper_bound) << "</td><td>"
      << (r.target.max_failure_probability ? FormatProbability(*r.target.max_failure_probability) : "—")
      << "</td><td>"
      << VerdictHtml(r)
      << "</td><td>" << (r.still_needed ? (*r.still_needed ? "≥ " + std::to_string(*r.still_needed) : std::string("0")) : "—") << "</td><td>"
      << (std::isfinite(r.worst_margin) ? FormatG(r.worst_margin, 4) + " " + Esc(r.unit) : "—")
      << "</td><td>" << (r.worst_episode ? std::to_string(*r.worst_episode) : "—") << "</td><td>";
    if (r.earliest_violation_s)
      h << FormatG(*r.earliest_violation_s, 4) << " s (" << *r.earliest_violation_episode << ") / "
        << FormatG(*r.median_violation_s, 4) << " s";
    else
      h << "—";
    h << "</td></tr>\n";
  }
  h << "</table>\n";


  h << "<h2>Episodes</h2>\n<p>Status: ";
  bool first = true;
  for (const auto& [status, count] : a.status_counts) {
    h << (first ? "" : ", ") << Esc(status) << " " << count;
    first = false;
  }
  h << ". Falls: " << a.falls << ". Survival (no fall and status ok): " << a.survived << " / " << a.n;
  if (a.n)
    h << " = " << Pct(static_cast<double>(a.survived) / static_cast<double>(a.n)) << ", "
      << ConfidenceText(a.confidence) << " Clopper-Pearson interval [" << Pct(a.survival_interval.lo)
      << ", " << Pct(a.survival_interval.hi) << "]";
  h << ".</p>\n";

  if (a.falls > 0) {
    const FallWarnings w = FallLeadTimes(a);
    h << "<h2>Falls and the violations before them</h2>\n<p>" << w.warned << " of " << w.falls.size()
      << " falls were preceded by a violation of another requirement";
    if (w.warned)
      h << "; lead time (fall − first violation) min " << FormatG(w.min_lead_s, 4) << " s, median "
        << FormatG(w.median_lead_s_all, 4) << " s, max " << FormatG(w.max_lead_s, 4) << " s";
    h << ".</p>\n<table><tr><th>requirement</th><th>falls it was violated before</th><th>median lead time</th></tr>\n";
    for (std::size_t r = 0; r < a.requirements.size(); ++r)
      h << "<tr><td>" << Esc(a.requirements[r].target.id) << "</td><td>" << w.warned_by[r] << " / " << w.falls.size()
        << "</td><td>" << (std::isfinite(w.median_lead_s[r]) ? FormatG(w.median_lead_s[r], 4) + " s" : std::string("—"))
        << "</td></tr>\n";
    h << "</table>\n" << FallList(a, links);
  }
  h << "<h2>Survival against push impulse</h2>\n" << SurvivalFigure(a);
  h << "<h2>Failure map by push direction and gait phase</h2>\n" << FailureMaps(a);
  h << "<h2>Margins</h2>\n";
  for (std::size_t j = 0; j < a.requirements.size(); ++j) h << MarginHistogram(a, j);

  h << "<h2>The worst episode</h2>\n";
  const EpisodeDigest* we = a.worst_episode ? a.Find(*a.worst_episode) : nullptr;
  if (!we) {
    h << "<p class=\"note\">No episode in the database.</p>\n";
  } else {
    h << "<p>Episode " << we->index << " (most negative normalised worst margin over the "
         "requirements): status "
      << Esc(StatusName(we->status)) << ", " << (we->fell ? "fell" : "did not fall");
    if (we->fell && we->t_fall_s)
      h << " at t = " << FormatG(*we->t_fall_s, 5) << " s (" << Esc(we->fall_reason) << ")";
    h << ". Replay: <code>" << Esc(ReplayCommand(a.db_path, we->index)) << "</code>";
    if (links) h << "; " << links->Link(we->index, "its replay page");
    h << "</p>\n";
    h << PushTable(*we);
    if (worst.trace) {
      try {
        h << TraceFigures(a, *we, *worst.trace);
      } catch (const InputError& e) {
        h << "<p class=\"note\">The replayed trace cannot be drawn: " << Esc(e.what()) << "</p>\n";
      }
    } else {
      h << "<p class=\"note\">The worst episode's trace is not available: "
        << Esc(worst.unavailable_reason) << "</p>\n";
    }
  }

  h << "<h2>Failing episodes</h2>\n";
  bool any = false;
  for (const auto& r : a.requirements) {
    if (r.failing_episodes.empty()) continue;
    any = true;
    h << "<p><b>" << Esc(r.target.id) << "</b>: " << r.failing_episodes.size() << " episodes. Replay:</p><ul>\n";
    for (std::size_t i = 0; i < r.failing_episodes.size() && i < 20; ++i)
      h << "<li><code>" << Esc(ReplayCommand(a.db_path, r.failing_episodes[i])) << "</code>"
        << (links ? " " + links->Link(r.failing_episodes[i], "replay page") : std::string()) << "</li>\n";
    if (r.failing_episodes.size() > 20)
      h << "<li>… and " << r.failing_episodes.size() - 20 << " more (summary.json lists all)</li>\n";
    h << "</ul>\n";
  }
  if (!any) h << "<p>None.</p>\n";
  if (links) h << links->NoteHtml(page_dir);

  h << "<h2>Method</h2>\n<ul>\n"
       "<li>Certification bounds: exact one-sided Clopper-Pearson lower and upper bounds (Boost.Math), never Wilson; "
       "“further episodes needed” assumes none of them fails, so it is a lower bound.</li>\n"
       "<li>Intervals in figures: two-sided exact Clopper-Pearson at the campaign's confidence.</li>\n"
       "<li>A fall is attributed to the last push that started before the fall time.</li>\n"
       "<li>Margins are signed distances in each requirement's unit; positive is satisfied and 0 "
       "passes. The worst episode is the one with the most negative margin divided by the "
       "monitor's characteristic scale.</li>\n</ul>\n";
  h << "<h2>Campaign and provenance</h2>\n<table>\n";
  auto row = [&](const std::string& k, const std::string& v) {
    h << "<tr><th>" << Esc(k) << "</th><td>" << v << "</td></tr>\n";
  };
  row("campaign", Esc(CampaignLine(a)));
  row("database", "<code>" + Esc(a.db_path) + "</code>");
  row("episodes", std::to_string(a.n) + " of " + std::to_string(m.episodes) + " planned" +
                      (a.n == m.episodes ? "" : " <span class=\"fail\">(incomplete run)</span>"));
  row("seed", std::to_string(m.seed));
  const StoredCampaign& c = a.campaign;
  if (!c.plant.empty()) row("plant", Esc(c.plant));
  if (!c.duration_s.is_null()) row("duration_s", Esc(c.duration_s.is_string() ? c.duration_s.get<std::string>() : c.duration_s.dump()));
  if (!c.controller.is_null()) row("controller", "<code>" + Esc(c.controller.dump()) + "</code>");
  if (!c.faults.is_null()) row("faults", "<code>" + Esc(c.faults.dump()) + "</code>");
  row("config hash", "<code>" + Esc(m.config_hash) + "</code>");
  row("protocol hash", "<code>" + Esc(ProtocolHash(ProtocolOf(c))) + "</code>");
  row("code version", "<code>" + Esc(m.code_version) + "</code>");
  row("created (UTC)", Esc(m.created_utc));
  if (m.provenance.is_object())
    for (auto it = m.provenance.begin(); it != m.provenance.end(); ++it)
      row("build: " + it.key(), Esc(it->is_string() ? it->get<std::string>() : it->dump()));
  h << "</table>\n";

  h << "</body></html>\n";
  return h.str();
}

void RunReport(const ReportOptions& options, const TraceProvider& trace_provider, std::ostream& out) {
  namespace fs = std::filesystem;
  // A run still writing the database is refused (its report would be of part of it and be
  // overwritten by the run's own summary); with a baseline, so is an incomplete run.
  CheckCompleteness(options.db_path,
                    {!options.baseline_file.empty(), options.allow_incomplete,
                     options.baseline_file.empty() ? "report" : "report --baseline"},
                    out);
  const CampaignAnalysis a = AnalyzeDatabase(options.db_path);
  if (!options.baseline_file.empty()) RefuseSweep(a, "report --baseline");
  std::string dir = options.out_dir;
  if (dir.empty()) {
    const fs::path parent = fs::path(options.db_path).parent_path();
    dir = parent.empty() ? "." : parent.string();
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw RuntimeFailure(dir + ": cannot create the output folder: " + ec.message());

  WorstTrace worst;
  if (!a.worst_episode) {
    worst.unavailable_reason = "the database has no episodes";
  } else if (!trace_provider) {
    worst.unavailable_reason = "no replay was available to this report";
  } else {
    try {
      worst.trace = trace_provider(*a.worst_episode);
    } catch (const std::exception& e) {
      worst.unavailable_reason = std::string("replaying episode ") +
                                 std::to_string(*a.worst_episode) + " failed: " + e.what();
    }
  }
  // Everything is rendered before anything is written.
  ReplayLinks links(options.db_path);
  std::string html = ReportHtml(a, worst, ReplayPagesAvailable() ? &links : nullptr, dir);
  const std::string summary_json = SummaryJson(a).dump(2) + "\n";
  const std::string summary_md = SummaryMarkdown(a);
  const std::string junit = JunitXml(a);
  std::string baseline;
  if (!options.baseline_file.empty()) baseline = BaselineJson(a).dump(2) + "\n";

  const fs::path d(dir);
  const std::vector<std::pair<std::string, const std::string*>> files = {
      {(d / "report.html").string(), &html},
      {(d / "summary.json").string(), &summary_json},
      {(d / "summary.md").string(), &summary_md},
      {(d / "junit.xml").string(), &junit}};
  for (const auto& [path, content] : files) {
    WriteFileAtomically(path, *content);
    out << "wrote " << path << "\n";
  }
  if (!options.baseline_file.empty()) {
    WriteFileAtomically(options.baseline_file, baseline);
    out << "wrote baseline " << options.baseline_file << "\n";
  }
  if (!worst.trace) out << "note: worst episode trace unavailable: " << worst.unavailable_reason << "\n";
  if (!links.empty()) out << "replay pages (linked from report.html): " << links.Command(dir) << "\n";
  // A push-recovery envelope's database also gets its polar figures.
  std::string envelope_pages;
  const std::string envelope = WriteEnvelopeReport(*ResultStore::Open(options.db_path, true), dir, &envelope_pages);
  if (!envelope.empty()) out << "wrote " << envelope << "\n";
  if (!envelope_pages.empty()) out << "replay pages (linked from envelope.html): " << envelope_pages << "\n";
  const std::string falsify = WriteFalsifyReport(*ResultStore::Open(options.db_path, true), dir);
  if (!falsify.empty()) out << "wrote " << falsify << "\n";
  // A sweep's database also gets its page (survival against each axis, paired points).
  const std::string sweep = WriteSweepReport(a, dir);
  if (!sweep.empty()) out << "wrote " << sweep << " and sweep.json\n";
}

}  // namespace gaitproof
