#include "engine/push_envelope.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"

namespace gaitproof {

namespace {

std::string Num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

}  // namespace

double EnvelopeGrid::Boundary(double direction_deg, double phase) const {
  const double step = 360.0 / directions;
  double d = std::fmod(direction_deg, 360.0);
  if (d < 0.0) d += 360.0;
  const double u = d / step;
  const double u0 = std::floor(u);
  const double fu = u - u0;
  const int i0 = static_cast<int>(u0) % directions;
  const int i1 = (i0 + 1) % directions;
  const double v = std::max(0.0, phase) * phases;
  int j0 = phases - 1, j1 = phases - 1;
  double fv = 0.0;
  if (v < phases - 1) {
    j0 = static_cast<int>(std::floor(v));
    j1 = j0 + 1;
    fv = v - j0;
  }
  const double row0 = (1.0 - fu) * At(i0, j0) + fu * At(i1, j0);
  const double row1 = (1.0 - fu) * At(i0, j1) + fu * At(i1, j1);
  return (1.0 - fv) * row0 + fv * row1;
}

double EnvelopeGrid::Min() const { return *std::min_element(impulse_Ns.begin(), impulse_Ns.end()); }
double EnvelopeGrid::Max() const { return *std::max_element(impulse_Ns.begin(), impulse_Ns.end()); }

std::string EnvelopeGrid::Problem() const {
  if (directions < 1) return "directions: expected at least 1, got " + std::to_string(directions);
  if (phases < 1) return "phases: expected at least 1, got " + std::to_string(phases);
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) return "duration_s: expected a pulse length > 0 s";
  const std::size_t n = static_cast<std::size_t>(directions) * static_cast<std::size_t>(phases);
  if (impulse_Ns.size() != n)
    return "impulse_Ns: expected " + std::to_string(n) + " cells (directions x phases), got " +
           std::to_string(impulse_Ns.size());
  for (std::size_t c = 0; c < n; ++c)
    if (!(impulse_Ns[c] >= 0.0) || !std::isfinite(impulse_Ns[c]))
      return "impulse_Ns[" + std::to_string(c) + "]: expected a finite impulse >= 0 N·s, got " + Num(impulse_Ns[c]);
  return "";
}

EnvelopeGrid EnvelopeGrid::FromEnvelopeJson(const nlohmann::json& j, const std::string& origin) {
  auto fail = [&](const std::string& key, const std::string& what) -> void {
    throw InputError(origin + ": key '" + key + "': " + what);
  };
  if (!j.is_object()) fail("", "expected the object a `gaitproof envelope` run writes to envelope.json");
  auto integer = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_number_integer()) fail(key, "expected an integer");
    return j[key].get<std::int64_t>();
  };
  EnvelopeGrid g;
  const std::int64_t nd = integer("directions"), np = integer("phases");
  if (nd < 1 || nd > 100000) fail("directions", "expected 1 to 100000, got " + std::to_string(nd));
  if (np < 1 || np > 100000) fail("phases", "expected 1 to 100000, got " + std::to_string(np));
  g.directions = static_cast<int>(nd);
  g.phases = static_cast<int>(np);
  if (!j.contains("duration_s") || !j["duration_s"].is_number()) fail("duration_s", "expected the pulse length in seconds");
  g.duration_s = j["duration_s"].get<double>();
  if (!j.contains("cells") || !j["cells"].is_array()) fail("cells", "expected the list of the envelope's cells");
  const auto& cells = j["cells"];
  const std::size_t n = static_cast<std::size_t>(nd * np);
  if (cells.size() != n)
    fail("cells", "expected " + std::to_string(n) + " cells (directions x phases), got " + std::to_string(cells.size()));
  for (std::size_t c = 0; c < n; ++c) {
    const std::string key = "cells[" + std::to_string(c) + "]";
    const auto& cell = cells[c];
    if (!cell.is_object()) fail(key, "expected an object");
    for (const char* k : {"direction_deg", "phase", "impulse_max_Ns"})
      if (!cell.contains(k) || !cell[k].is_number()) fail(key + "." + k, "expected a number");
    // Phase-major, as RunEnvelope lays the cells out.
    const double want_dir = 360.0 * static_cast<double>(c % static_cast<std::size_t>(nd)) / static_cast<double>(nd);
    const double want_phase = static_cast<double>(c / static_cast<std::size_t>(nd)) / static_cast<double>(np);
    if (std::abs(cell["direction_deg"].get<double>() - want_dir) > 1e-9)
      fail(key + ".direction_deg", "expected " + Num(want_dir) + " (cells phase-major, direction 360·i/directions)");
    if (std::abs(cell["phase"].get<double>() - want_phase) > 1e-9)
      fail(key + ".phase", "expected " + Num(want_phase) + " (cells phase-major, phase j/phases)");
    g.impulse_Ns.push_back(cell["impulse_max_Ns"].get<double>());
  }
  const std::string problem = g.Problem();
  if (!problem.empty()) throw InputError(origin + ": " + problem);
  return g;
}

void EnvelopeGrid::Load(const ConfigNode& n) {
  n.ExpectMapWithKeys({"directions", "phases", "duration_s", "impulse_Ns"});
  for (const char* k : {"directions", "phases", "duration_s", "impulse_Ns"})
    if (!n.node()[k]) n.Fail(std::string("expected '") + k + "'");
  directions = static_cast<int>(n.Child("directions").AsInt(Range::Closed(1.0, 100000.0)));
  phases = static_cast<int>(n.Child("phases").AsInt(Range::Closed(1.0, 100000.0)));
  duration_s = n.Child("duration_s").AsDouble(Range::Positive());
  const ConfigNode cells = n.Child("impulse_Ns");
  if (!cells.IsSequence()) cells.Fail("expected a list of impulses, one per cell (phase-major)");
  impulse_Ns.clear();
  for (std::size_t c = 0; c < cells.node().size(); ++c) impulse_Ns.push_back(cells.Element(c).AsDouble(Range::NonNegative()));
  const std::string problem = Problem();
  if (!problem.empty()) n.Fail(problem);
}

nlohmann::json EnvelopeGrid::ToJson() const {
  return {{"directions", directions}, {"phases", phases}, {"duration_s", duration_s}, {"impulse_Ns", impulse_Ns}};
}

}  // namespace gaitproof
