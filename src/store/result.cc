#include "store/result.h"

#include <cmath>
#include <limits>

namespace gaitproof {

namespace {
nlohmann::json FiniteOrNull(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;
}

nlohmann::json D(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
}

double FromD(const nlohmann::json& j) {
  if (j.is_number()) return j.get<double>();
  const std::string s = j.get<std::string>();
  if (s == "inf") return std::numeric_limits<double>::infinity();
  if (s == "-inf") return -std::numeric_limits<double>::infinity();
  return std::numeric_limits<double>::quiet_NaN();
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

nlohmann::json ResultToWire(const EpisodeResult& r) {
  nlohmann::json vs = nlohmann::json::array();
  for (const Verdict& v : r.verdicts)
    vs.push_back({{"id", v.requirement_id},
                  {"monitor", v.monitor},
                  {"unit", v.unit},
                  {"passed", v.passed},
                  {"worst_margin", D(v.worst_margin)},
                  {"t_worst_s", D(v.t_worst_s)},
                  {"first_violation_s", v.first_violation_s ? D(*v.first_violation_s) : nlohmann::json(nullptr)},
                  {"violation_duration_s", D(v.violation_duration_s)},
                  {"undefined_duration_s", D(v.undefined_duration_s)},
                  {"char_scale", D(v.char_scale)},
                  {"n_samples", v.n_samples},
                  {"reason", v.reason}});
  return {{"index", r.index},
          {"seed", r.seed},
          {"params", r.params},
          {"fell", r.fell},
          {"t_fall_s", r.t_fall_s ? D(*r.t_fall_s) : nlohmann::json(nullptr)},
          {"fall_reason", r.fall_reason},
          {"status", r.status},
          {"steps", r.steps},
          {"sim_time_s", D(r.sim_time_s)},
          {"terminated_early", r.terminated_early},
          {"figures", r.figures},
          {"verdicts", vs},
          {"wall_time_s", D(r.wall_time_s)},
          {"origin", r.origin},
          {"scenario", r.scenario}};
}

EpisodeResult ResultFromWire(const nlohmann::json& j) {
  EpisodeResult r;
  r.index = j.at("index").get<std::int64_t>();
  r.seed = j.at("seed").get<std::uint64_t>();
  r.params = j.at("params");
  r.fell = j.at("fell").get<bool>();
  if (!j.at("t_fall_s").is_null()) r.t_fall_s = FromD(j["t_fall_s"]);
  r.fall_reason = j.at("fall_reason").get<std::string>();
  r.status = j.at("status").get<std::string>();
  r.steps = j.at("steps").get<std::int64_t>();
  r.sim_time_s = FromD(j.at("sim_time_s"));
  r.terminated_early = j.at("terminated_early").get<bool>();
  r.figures = j.at("figures");
  for (const auto& o : j.at("verdicts")) {
    Verdict v;
    v.requirement_id = o.at("id").get<std::string>();
    v.monitor = o.at("monitor").get<std::string>();
    v.unit = o.at("unit").get<std::string>();
    v.passed = o.at("passed").get<bool>();
    v.worst_margin = FromD(o.at("worst_margin"));
    v.t_worst_s = FromD(o.at("t_worst_s"));
    if (!o.at("first_violation_s").is_null()) v.first_violation_s = FromD(o["first_violation_s"]);
    v.violation_duration_s = FromD(o.at("violation_duration_s"));
    v.undefined_duration_s = FromD(o.at("undefined_duration_s"));
    v.char_scale = FromD(o.at("char_scale"));
    v.n_samples = o.at("n_samples").get<long>();
    v.reason = o.at("reason").get<std::string>();
    r.verdicts.push_back(std::move(v));
  }
  r.wall_time_s = FromD(j.at("wall_time_s"));
  r.origin = j.at("origin");
  r.scenario = j.at("scenario");
  return r;
}

}  // namespace gaitproof
