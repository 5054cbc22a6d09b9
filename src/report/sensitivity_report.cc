#include "report/sensitivity_report.h"

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <vector>

#include "report/io.h"
#include "report/svg.h"

namespace gaitproof {

namespace {

std::string Num(const nlohmann::json& v, int digits = 3) {
  return v.is_number() ? FormatG(v.get<double>(), digits) : std::string("—");
}

double Val(const nlohmann::json& v, double fallback) { return v.is_number() ? v.get<double>() : fallback; }

/// One output's bar chart: per input, the first-order index (left bar) and the total index
/// (right bar), each with its interval as a whisker.
std::string Chart(const nlohmann::json& out, const std::string& confidence) {
  const nlohmann::json& ins = out["indices"];
  const auto n = static_cast<double>(ins.size());
  double lo = 0.0, hi = 1.0;
  for (const auto& x : ins)
    for (const char* k : {"first_order", "total"})
      for (const char* b : {"index", "lo", "hi"}) {
        lo = std::min(lo, Val(x[k][b], 0.0));
        hi = std::max(hi, Val(x[k][b], 0.0));
      }
  lo = std::min(lo, -0.08);  // room for the input names under the axis
  SvgPlot p("Sobol' indices of the " + out["output"].get<std::string>(), {-0.5, n - 0.5, "input (numbered as in the table)"},
            {lo - 0.02, hi + 0.02, "index (share of the output's variance)"}, 640, 360);
  p.HLine(0.0, "#555", "");
  const std::string c1 = "#1f5fa8", c2 = "#e08a1e";
  auto whisker = [&](double x, const nlohmann::json& e) {
    if (!e["lo"].is_number() || !e["hi"].is_number()) return;
    const double a = e["lo"].get<double>(), b = e["hi"].get<double>();
    p.Line({x, x}, {a, b}, "#222", "", 1.2);
    p.Line({x - 0.05, x + 0.05}, {a, a}, "#222", "", 1.2);
    p.Line({x - 0.05, x + 0.05}, {b, b}, "#222", "", 1.2);
  };
  for (std::size_t k = 0; k < ins.size(); ++k) {
    const double x = static_cast<double>(k);
    const nlohmann::json& f = ins[k]["first_order"];
    const nlohmann::json& t = ins[k]["total"];
    const double fv = Val(f["index"], 0.0), tv = Val(t["index"], 0.0);
    p.Rect(x - 0.36, std::min(0.0, fv), x - 0.02, std::max(0.0, fv), c1, "none",
           ins[k]["input"].get<std::string>() + ": first-order " + Num(f["index"]) + " [" + Num(f["lo"]) + ", " + Num(f["hi"]) + "]");
    p.Rect(x + 0.02, std::min(0.0, tv), x + 0.36, std::max(0.0, tv), c2, "none",
           ins[k]["input"].get<std::string>() + ": total " + Num(t["index"]) + " [" + Num(t["lo"]) + ", " + Num(t["hi"]) + "]");
    whisker(x - 0.19, f);
    whisker(x + 0.19, t);
    p.Label(x, lo + 0.01, ins[k]["input"].get<std::string>(), 9);
  }
  p.Legend("first-order index", c1, "band");
  p.Legend("total index", c2, "band");
  p.Legend(confidence + " bootstrap interval", "#222", "line");
  return p.Render();
}

}  // namespace

std::string WriteSensitivityReport(const ResultStore& store, const std::string& dir) {
  const auto info = store.GetInfo("sensitivity");
  if (!info) return {};
  const nlohmann::json& j = *info;
  const Manifest m = store.ReadManifest();
  const std::string conf = FormatG(j["interval"]["confidence"].get<double>(), 3);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>gaitproof sensitivity: "
    << XmlEscape(m.campaign_name) << "</title>\n<style>" << PageCss() << "</style></head><body>\n<h1>Sensitivity of "
    << XmlEscape(j["requirement"].get<std::string>() == "any" ? std::string("any requirement")
                                                              : j["requirement"].get<std::string>())
    << ": " << XmlEscape(m.campaign_name) << "</h1>\n";
  h << "<table><tr><th>method</th><td>" << XmlEscape(j["method"].get<std::string>()) << "</td></tr>\n"
    << "<tr><th>estimator</th><td>" << XmlEscape(j["estimator"].get<std::string>()) << "</td></tr>\n"
    << "<tr><th>base sample size N</th><td>" << j["size"].dump() << " (seed " << j["seed"].dump() << ")</td></tr>\n"
    << "<tr><th>episodes run</th><td>" << j["episodes"].dump() << " (" << XmlEscape(j["episodes_definition"].get<std::string>())
    << "), " << j["failures"].dump() << " failed</td></tr>\n"
    << "<tr><th>interval</th><td>" << conf << ": " << XmlEscape(j["interval"]["definition"].get<std::string>()) << "</td></tr>\n"
    << "<tr><th>wall time</th><td>" << FormatG(j["wall_time_s"].get<double>(), 3) << " s</td></tr>\n</table>\n";
  h << "<h2>Inputs</h2>\n<table><tr><th>#</th><th>input</th><th>distribution</th></tr>\n";
  for (std::size_t k = 0; k < j["inputs"].size(); ++k) {
    const auto& in = j["inputs"][k];
    std::string dist = in.contains("lo") ? "uniform on [" + FormatG(in["lo"].get<double>(), 4) + ", " +
                                               FormatG(in["hi"].get<double>(), 4) + "]" +
                                               (in.value("scale", false) ? " (a factor on the campaign's value)" : "")
                                         : in["distribution"].get<std::string>() + "; " + in["what"].get<std::string>();
    h << "<tr><td>" << k << "</td><td>" << XmlEscape(in["input"].get<std::string>()) << "</td><td>" << XmlEscape(dist)
      << "</td></tr>\n";
  }
  h << "</table>\n<p>The first-order index of an input is the share of the output's variance that its own value "
       "explains; the total index adds every interaction it takes part in. A total index near 0 means the input can be "
       "fixed anywhere in its range without changing the outcome; a total index well above the first-order one means "
       "its effect depends on the other inputs. Indices are estimates: read them with their intervals (an estimate "
       "slightly below 0 is an index of 0).</p>\n";
  for (const auto& out : j["outputs"]) {
    h << "<h2>" << XmlEscape(out["output"].get<std::string>()) << "</h2>\n<p>" << XmlEscape(out["definition"].get<std::string>())
      << ". Mean " << Num(out["mean"], 4) << ", variance " << Num(out["variance"], 4) << ".</p>\n";
    if (!out["defined"].get<bool>()) {
      h << "<p><b>No indices:</b> " << XmlEscape(out.value("note", std::string())) << "</p>\n";
      continue;
    }
    if (out.contains("note")) h << "<p><b>Note:</b> " << XmlEscape(out["note"].get<std::string>()) << "</p>\n";
    h << "<figure>" << Chart(out, conf) << "<figcaption>Bars: the indices; whiskers: their " << conf
      << " bootstrap intervals.</figcaption></figure>\n";
    h << "<table><tr><th>#</th><th>input</th><th>first-order</th><th>" << conf << " interval</th><th>total</th><th>" << conf
      << " interval</th></tr>\n";
    for (std::size_t k = 0; k < out["indices"].size(); ++k) {
      const auto& x = out["indices"][k];
      h << "<tr><td>" << k << "</td><td>" << XmlEscape(x["input"].get<std::string>()) << "</td><td>"
        << Num(x["first_order"]["index"]) << "</td><td>[" << Num(x["first_order"]["lo"]) << ", " << Num(x["first_order"]["hi"])
        << "]</td><td>" << Num(x["total"]["index"]) << "</td><td>[" << Num(x["total"]["lo"]) << ", " << Num(x["total"]["hi"])
        << "]</td></tr>\n";
    }
    h << "</table>\n";
  }
  h << "<p>Every episode is in results.db; a row replays with <code>" << XmlEscape(j["replay"].get<std::string>())
    << "</code>.</p>\n</body></html>\n";
  const std::string path = (std::filesystem::path(dir) / "sensitivity.html").string();
  WriteFileAtomically(path, h.str());
  return path;
}

}  // namespace gaitproof
