#include "report/replay_page.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdint>
#include <cstdio>
#include <map>

#include "core/error.h"
#include "report/io.h"
#include "report/replay_assets.h"

namespace gaitproof {

namespace {

/// One series as integers at scale `k` (value·k rounded); null for a non-finite sample.
nlohmann::json Series(const std::vector<double>& v, double k) {
  nlohmann::json out = nlohmann::json::array();
  for (double x : v) {
    if (std::isfinite(x))
      out.push_back(static_cast<std::int64_t>(std::llround(x * k)));
    else
      out.push_back(nullptr);
  }
  return {{"k", k}, {"v", std::move(out)}};
}

bool Has(const Trace& t, const std::string& name) {
  for (const std::string& c : t.columns)
    if (c == name) return true;
  return false;
}

/// Trace column → page series, with the scale each is rounded to: 1 mm and 1 mrad for what is
/// drawn, 0.1 mm for the panels' curves, 0.01 N for pushes.
struct Mapping {
  const char* series;
  const char* column;
  double k;
};
constexpr Mapping kDrawn[] = {
    {"com_x", "com_x_W", 1e3},      {"com_y", "com_y_W", 1e3},       {"com_z", "com_z_W", 1e3},
    {"zmp_x", "zmp_x_W", 1e3},      {"zmp_y", "zmp_y_W", 1e3},       {"cp_x", "cp_x_W", 1e3},
    {"cp_y", "cp_y_W", 1e3},        {"fr_x", "foot_r_x_W", 1e3},     {"fr_y", "foot_r_y_W", 1e3},
    {"fr_yaw", "foot_r_yaw_W", 1e3}, {"fr_c", "foot_r_contact", 1.0}, {"fl_x", "foot_l_x_W", 1e3},
    {"fl_y", "foot_l_y_W", 1e3},     {"fl_yaw", "foot_l_yaw_W", 1e3}, {"fl_c", "foot_l_contact", 1.0},
    {"push_x", "push_x_N", 1e2},    {"push_y", "push_y_N", 1e2},     {"push_z", "push_z_N", 1e2},
    {"com_ax", "true_cx", 1e4},     {"com_ay", "true_cy", 1e4},      {"zmp_ax", "zmp_x", 1e4},
    {"zmp_ay", "zmp_y", 1e4},       {"cp_ax", "cp_x", 1e4},          {"cp_ay", "cp_y", 1e4},
};
constexpr Mapping kBase[] = {
    {"base_x", "base_x_W", 1e3}, {"base_y", "base_y_W", 1e3}, {"base_z", "base_z_W", 1e3},
    {"base_qw", "base_qw", 1e4}, {"base_qx", "base_qx", 1e4}, {"base_qy", "base_qy", 1e4},
    {"base_qz", "base_qz", 1e4},
};

/// The planned foothold of each tick in {W}: the controller's step L in the support frame.
void PlannedFootholds(const Trace& t, nlohmann::json& series) {
  const auto fx = t.Values("foot_x_W"), fy = t.Values("foot_y_W"), yaw = t.Values("foot_yaw_W");
  const auto lx = t.Values("L_x"), ly = t.Values("L_y");
  std::vector<double> px(fx.size()), py(fx.size());
  for (std::size_t i = 0; i < fx.size(); ++i) {
    px[i] = fx[i] + std::cos(yaw[i]) * lx[i] - std::sin(yaw[i]) * ly[i];
    py[i] = fy[i] + std::sin(yaw[i]) * lx[i] + std::cos(yaw[i]) * ly[i];
  }
  series["plan_x"] = Series(px, 1e3);
  series["plan_y"] = Series(py, 1e3);
}

/// The support ankle at the start and after each support exchange: the reached footholds.
nlohmann::json ReachedFootholds(const Trace& t) {
  const auto tt = t.Values("t"), steps = t.Values("step_count");
  const auto fx = t.Values("foot_x_W"), fy = t.Values("foot_y_W"), yaw = t.Values("foot_yaw_W");
  nlohmann::json out = nlohmann::json::array();
  auto r3 = [](double x) { return std::round(x * 1e3) / 1e3; };
  for (std::size_t i = 0; i < tt.size(); ++i)
    if (i == 0 || steps[i] != steps[i - 1])
      out.push_back({{"t", r3(tt[i])}, {"x", r3(fx[i])}, {"y", r3(fy[i])}, {"yaw", r3(yaw[i])}});
  return out;
}

/// Each requirement's first violation, the fall, and the start of each push.
nlohmann::json Events(const ReplayRun& run) {
  nlohmann::json ev = nlohmann::json::array();
  auto r3 = [](double x) { return std::round(x * 1e3) / 1e3; };
  for (const Verdict& v : run.result.verdicts)
    if (v.first_violation_s) ev.push_back({{"t", r3(*v.first_violation_s)}, {"kind", "violation"}, {"label", v.requirement_id}});
  if (run.result.t_fall_s) ev.push_back({{"t", r3(*run.result.t_fall_s)}, {"kind", "fall"}, {"label", "fall"}});
  const auto tt = run.trace.Values("t"), px = run.trace.Values("push_x_N"), py = run.trace.Values("push_y_N"),
             pz = run.trace.Values("push_z_N");
  bool was = false;
  for (std::size_t i = 0; i < tt.size(); ++i) {
    const double f = std::sqrt(px[i] * px[i] + py[i] * py[i] + pz[i] * pz[i]);
    if (f > 0.0 && !was) {
      char label[64];
      std::snprintf(label, sizeof label, "push %.1f N", f);
      ev.push_back({{"t", r3(tt[i])}, {"kind", "push"}, {"label", label}});
    }
    was = f > 0.0;
  }
  return ev;
}

nlohmann::json RunJson(const ReplayRun& run) {
  const Trace& t = run.trace;
  nlohmann::json series;
  series["t"] = Series(t.Values("t"), 1e3);
  for (const Mapping& m : kDrawn) series[m.series] = Series(t.Values(m.column), m.k);
  PlannedFootholds(t, series);
  nlohmann::json margins = nlohmann::json::array();
  for (const Verdict& v : run.result.verdicts) {
    const std::string col = "margin_" + v.requirement_id;
    if (!Has(t, col)) continue;
    margins.push_back(v.requirement_id);
    series["m_" + v.requirement_id] = Series(t.Values(col), 1e4);
  }
  nlohmann::json joints = nlohmann::json::array();
  if (!run.urdf.empty()) {
    for (const Mapping& m : kBase) series[m.series] = Series(t.Values(m.column), m.k);
    for (const std::string& c : t.columns)
      if (c.rfind("q_", 0) == 0) {
        joints.push_back(c.substr(2));
        series[c] = Series(t.Values(c), 1e3);
      }
  }
  nlohmann::json out = {{"label", run.label},       {"series", std::move(series)},
                        {"margins", margins},       {"joints", joints},
                        {"footholds", ReachedFootholds(t)}, {"events", Events(run)},
                        {"t_fall", nullptr},        {"fall_reason", run.result.fall_reason}};
  if (run.result.t_fall_s) out["t_fall"] = *run.result.t_fall_s;
  if (!run.urdf.empty()) out["urdf"] = run.urdf;
  return out;
}

/// JSON inside a script element: "</" would close it, so it is written "<\/" (the same string).
std::string ScriptSafe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (std::size_t i = 0; i < json.size(); ++i) {
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') {
      out += "<\\/";
      ++i;
    } else {
      out += json[i];
    }
  }
  return out;
}

constexpr const char* kStyle = R"(
body{font-family:system-ui,sans-serif;margin:12px;color:#222;background:#fff}
h1{font-size:18px;margin:0 0 2px}.sub{color:#555;font-size:13px;margin-bottom:8px}
.views{display:flex;gap:8px;width:100%}.view{position:relative;flex:1;border:1px solid #ccc}
.view canvas{display:block}.view-label{position:absolute;left:6px;top:4px;font-weight:600;font-size:13px}
.view-status{position:absolute;left:6px;bottom:4px;font-size:13px;color:#b71c1c;font-weight:600}
.bar{display:flex;gap:12px;align-items:center;margin:6px 0;font-size:13px}.time{font-family:monospace}
.track{position:relative;height:36px}#gp-slider{width:100%;margin:0}
.marks{position:relative;height:14px}.mark{position:absolute;width:3px;height:14px;margin-left:-1px;cursor:pointer}
.mark.push{background:#d81b60}.mark.violation{background:#ef6c00}.mark.fall{background:#b71c1c;width:5px}
.mark.difference{background:#6a1b9a;width:5px}
.legend{font-size:12px;margin:4px 0}.panels{display:flex;flex-wrap:wrap;gap:8px}.panel{flex:1}
.note{font-size:12px;color:#555}
)";

}  // namespace

bool ReplayPagesAvailable() { return ReplayScriptAvailable(); }

std::string ReplayPageFileName(std::int64_t index) { return "episode-" + std::to_string(index) + ".html"; }

std::string ReplayPagesCommand(const std::string& db_path, const std::vector<std::int64_t>& episodes,
                               const std::string& dir, const std::string& against) {
  std::string list;
  for (std::int64_t i : episodes) list += (list.empty() ? "" : ",") + std::to_string(i);
  return "gaitproof replay " + db_path + " --episodes " + list + (against.empty() ? "" : " --against " + against) +
         " --html-dir " + dir;
}

nlohmann::json ReplayPageJson(const ReplayPageData& page) {
  if (page.runs.empty()) throw InputError("replay page: no run to draw");
  static const char* kNeeded[] = {"t", "step_count", "foot_x_W", "foot_y_W", "foot_yaw_W", "L_x", "L_y"};
  for (const ReplayRun& run : page.runs) {
    for (const char* c : kNeeded)
      if (!Has(run.trace, c)) throw InputError("replay page: trace of " + run.label + " has no column '" + c + "'");
    for (const Mapping& m : kDrawn)
      if (!Has(run.trace, m.column))
        throw InputError("replay page: trace of " + run.label + " has no column '" + m.column + "'");
    if (!run.urdf.empty())
      for (const Mapping& m : kBase)
        if (!Has(run.trace, m.column))
          throw InputError("replay page: trace of " + run.label + " has no column '" + m.column + "'");
  }
  nlohmann::json runs = nlohmann::json::array();
  for (const ReplayRun& run : page.runs) runs.push_back(RunJson(run));
  nlohmann::json j = {{"format", "gaitproof-replay-1"},
                      {"dt", page.dt_s},
                      {"z0", page.com_height_m},
                      {"foot", {{"xb", page.foot.x_back()}, {"xf", page.foot.x_front()}, {"yr", page.foot.y_right()},
                                {"yl", page.foot.y_left()}}},
                      {"runs", std::move(runs)}};
  for (auto& r : j["runs"]) r["z0"] = page.com_height_m;
  if (page.first_difference)
    j["first_difference"] = {{"t", std::round(page.first_difference->t_s * 1e3) / 1e3},
                             {"label", page.first_difference->label}};
  return j;
}

std::string ReplayPageHtml(const ReplayPageData& page) {
  if (!ReplayScriptAvailable())
    throw RuntimeFailure("this build has no replay page: node or web/node_modules was missing when it was "
                         "configured (run scripts/setup.sh, then configure again; docs/replay.md)");
  const std::string data = ScriptSafe(ReplayPageJson(page).dump());
  std::string html;
  html.reserve(data.size() + 800000);
  html += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>";
  html += XmlEscape(page.title);
  html += "</title>\n<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
          "script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data: blob:\">\n<style>";
  html += kStyle;
  html += "</style></head><body>\n<h1>" + XmlEscape(page.title) + "</h1>\n<div class=\"sub\">" + XmlEscape(page.subtitle) +
          "</div>\n<div id=\"gp-replay\"></div>\n<p class=\"note\">Drag to turn the view, scroll to zoom; click a panel "
          "or a mark under the slider to go to its time. Made by gaitproof replay (docs/replay.md).</p>\n";
  html += "<script id=\"gp-data\" type=\"application/json\">" + data + "</script>\n<script>";
  html += ReplayScript();
  html += "</script>\n<script>GaitproofReplay.start(JSON.parse(document.getElementById('gp-data').textContent));"
          "</script>\n</body></html>\n";
  return html;
}

std::string ReplayLinks::Link(std::int64_t index, const std::string& text) {
  if (std::find(episodes_.begin(), episodes_.end(), index) == episodes_.end()) episodes_.push_back(index);
  return "<a href=\"" + XmlEscape(folder_) + "/" + ReplayPageFileName(index) + "\">" + text + "</a>";
}

std::string ReplayLinks::Folder(const std::string& page_dir) const {
  return (std::filesystem::path(page_dir) / folder_).string();
}

std::string ReplayLinks::Command(const std::string& page_dir) const {
  std::vector<std::int64_t> sorted = episodes_;
  std::sort(sorted.begin(), sorted.end());
  return ReplayPagesCommand(db_, sorted, Folder(page_dir), against_);
}

std::string ReplayLinks::NoteHtml(const std::string& page_dir) const {
  if (episodes_.empty()) return {};
  return "<p class=\"note\">The replay pages linked here (" + std::to_string(episodes_.size()) +
         " episodes, the episode in 3D: docs/replay.md) are written into the folder <code>" + XmlEscape(folder_) +
         "/</code> beside this page by <code>" + XmlEscape(Command(page_dir)) + "</code></p>\n";
}

}  // namespace gaitproof
