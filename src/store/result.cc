#include "store/result.h"

#include <cmath>

namespace gaitproof {

namespace {
nlohmann::json FiniteOrNull(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;
}
}  // namespace

nlohmann::json ResultToJson(const EpisodeResult& r) {
  nlohmann::json j;
  j["index"] = r.index;
  j["seed"] = r.seed;
  j["params"] = r.params;
  j["fell"] = r.fell;
  j["t_fall_s"] = r.t_fall_s ? nlohmann::json(*r.t_fall_s) : nlohmann::json(nullptr);
  j["fall_reason"] = r.fall_reason;
  j["status"] = r.status;
  j["steps"] = r.steps;
  j["sim_time_s"] = r.sim_time_s;
  j["terminated_early"] = r.terminated_early;
  j["figures"] = r.figures;
  nlohmann::json vs = nlohmann::json::array();
  for (const auto& v : r.verdicts) {
    nlohmann::json o;
    o["id"] = v.requirement_id;
    o["monitor"] = v.monitor;
    o["unit"] = v.unit;
    o["passed"] = v.passed;
    o["worst_margin"] = FiniteOrNull(v.worst_margin);
    o["t_worst_s"] = v.t_worst_s;
    o["first_violation_s"] =
        v.first_violation_s ? nlohmann::json(*v.first_violation_s) : nlohmann::json(nullptr);
    o["violation_duration_s"] = v.violation_duration_s;
    o["undefined_duration_s"] = v.undefined_duration_s;
    o["char_scale"] = v.char_scale;
    o["n_samples"] = v.n_samples;
    o["reason"] = v.reason;
    vs.push_back(std::move(o));
  }
  j["verdicts"] = std::move(vs);
  // A chosen (not sampled) episode says what chose it and what it ran; a sampled one is a pure
  // function of its index, and its export is what it has always been.
  if (r.origin.is_object() && r.origin.value("kind", "sampled") != "sampled") {
    j["origin"] = r.origin;
    j["scenario"] = r.scenario;
  }
  return j;
}

}  // namespace gaitproof
