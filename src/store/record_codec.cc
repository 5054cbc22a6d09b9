#include "store/record_codec.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace gaitproof {

const char* StatusName(EpisodeStatus s) {
  switch (s) {
    case EpisodeStatus::kOk: return "ok";
    case EpisodeStatus::kSolverFailure: return "solver_failure";
    case EpisodeStatus::kTimeout: return "timeout";
    case EpisodeStatus::kCrash: return "crash";
  }
  return "ok";
}

std::optional<EpisodeStatus> ParseStatus(const std::string& name) {
  for (EpisodeStatus s : {EpisodeStatus::kOk, EpisodeStatus::kSolverFailure, EpisodeStatus::kTimeout,
                          EpisodeStatus::kCrash})
    if (name == StatusName(s)) return s;
  return std::nullopt;
}

EpisodeStatus StatusFromText(const std::string& name, const std::string& where) {
  if (const auto s = ParseStatus(name)) return *s;
  throw InputError(where + ": unknown episode status '" + name +
                   "' (expected ok, solver_failure, timeout or crash; the database is damaged or of another format)");
}

namespace {

using json = nlohmann::json;

json Num(double v, Doubles d) {
  if (d == Doubles::kPlain || std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
}

json OptNum(const std::optional<double>& v, Doubles d) { return v ? Num(*v, d) : json(nullptr); }

/// Reads one JSON object's keys strictly; every failure names `where` and the key.
class Reader {
 public:
  Reader(const json& j, std::string where, std::string prefix = "")
      : j_(j), where_(std::move(where)), prefix_(std::move(prefix)) {
    if (!j_.is_object()) Fail("", "expected an object");
  }
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    const std::string k = prefix_ + key;
    throw InputError(where_ + (k.empty() ? "" : ": key '" + k + "'") + ": " + what +
                     " (the database is damaged or of another format)");
  }
  bool Has(const char* key) const { return j_.contains(key); }
  const json& At(const char* key) const {
    const auto it = j_.find(key);
    if (it == j_.end()) Fail(key, "missing");
    return *it;
  }
  /// A double: a number, null (a non-finite value the store kept as null: NaN), or the wire's
  /// "inf", "-inf", "nan".
  static std::optional<double> AsDouble(const json& v) {
    if (v.is_number()) return v.get<double>();
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (v.is_string()) {
      const std::string& s = v.get_ref<const std::string&>();
      if (s == "inf") return std::numeric_limits<double>::infinity();
      if (s == "-inf") return -std::numeric_limits<double>::infinity();
      if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    }
    return std::nullopt;
  }
  double Double(const char* key) const {
    const auto v = AsDouble(At(key));
    if (!v) Fail(key, "expected a number");
    return *v;
  }
  std::optional<double> OptDouble(const char* key) const {
    const json& v = At(key);
    if (v.is_null()) return std::nullopt;
    return Double(key);
  }
  std::int64_t Int(const char* key) const {
    const json& v = At(key);
    if (!v.is_number_integer()) Fail(key, "expected an integer");
    return v.get<std::int64_t>();
  }
  std::size_t Index(const char* key) const {
    const json& v = At(key);
    if (!v.is_number_unsigned()) Fail(key, "expected a non-negative integer");
    return v.get<std::size_t>();
  }
  bool Bool(const char* key) const {
    const json& v = At(key);
    if (!v.is_boolean()) Fail(key, "expected true or false");
    return v.get<bool>();
  }
  std::string String(const char* key) const {
    const json& v = At(key);
    if (!v.is_string()) Fail(key, "expected a string");
    return v.get<std::string>();
  }
  const json& Array(const char* key) const {
    const json& v = At(key);
    if (!v.is_array()) Fail(key, "expected a list");
    return v;
  }
  template <std::size_t N>
  std::array<double, N> Fixed(const char* key) const {
    const json& v = Array(key);
    if (v.size() != N) Fail(key, "expected " + std::to_string(N) + " numbers");
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) {
      const auto x = AsDouble(v[i]);
      if (!x) Fail(key, "expected " + std::to_string(N) + " numbers");
      out[i] = *x;
    }
    return out;
  }
  std::vector<double> DoubleList(const char* key) const {
    std::vector<double> out;
    for (const json& e : Array(key)) {
      const auto x = AsDouble(e);
      if (!x) Fail(key, "expected a list of numbers");
      out.push_back(*x);
    }
    return out;
  }
  std::string Sub(const char* key, std::size_t i) const {
    return prefix_ + key + "[" + std::to_string(i) + "].";
  }
  const std::string& where() const { return where_; }

 private:
  const json& j_;
  std::string where_;
  std::string prefix_;
};

json FaultToJson(const FaultRecord& f, Doubles d) {
  json e = {{"fault", f.fault}, {"channel", f.channel}, {"type", f.type}, {"present", f.present}};
  if (f.value) {
    json v = json::array();
    for (double x : *f.value) v.push_back(Num(x, d));
    e["value"] = std::move(v);
  }
  e["t_open_s"] = OptNum(f.t_open_s, d);
  e["t_active_s"] = OptNum(f.t_active_s, d);
  const bool finite = std::isfinite(f.max_abs_effect);
  e["max_abs_effect"] = finite ? json(f.max_abs_effect) : d == Doubles::kWire ? Num(f.max_abs_effect, d) : json(nullptr);
  if (!finite) e["non_finite"] = true;
  return e;
}

PushRecord PushFromJson(const Reader& r) {
  PushRecord p;
  p.fault = r.Index("fault");
  p.t_s = r.Double("t_s");
  p.duration_s = r.Double("duration_s");
  p.force_N = r.Fixed<3>("force_N");
  p.impulse_Ns = r.Double("impulse_Ns");
  p.support = r.String("support");
  p.phase = r.Double("phase");
  p.step = r.Int("step");
  if (r.Has("plant_support")) p.plant_support = r.String("plant_support");
  if (r.Has("plant_step")) p.plant_step = r.Int("plant_step");
  if (r.Has("profile")) p.profile = r.String("profile");
  if (r.Has("envelope_k")) p.envelope_k = r.Double("envelope_k");
  return p;
}

FaultRecord FaultFromJson(const Reader& r) {
  FaultRecord f;
  f.fault = r.Index("fault");
  f.channel = r.String("channel");
  f.type = r.String("type");
  f.present = r.Bool("present");
  if (r.Has("value")) f.value = r.DoubleList("value");
  f.t_open_s = r.OptDouble("t_open_s");
  f.t_active_s = r.OptDouble("t_active_s");
  f.max_abs_effect = r.Double("max_abs_effect");
  // A non-finite effect stored as null: infinite (a force or deviation without bound) unless
  // the wire says which.
  if (r.At("max_abs_effect").is_null()) f.max_abs_effect = std::numeric_limits<double>::infinity();
  return f;
}

SweepRecord SweepFromJson(const Reader& r) {
  SweepRecord s;
  s.point = r.Int("point");
  s.episode = r.Int("episode");
  const json& v = r.At("values");
  if (!v.is_object()) r.Fail("values", "expected a map of axis values");
  for (auto it = v.begin(); it != v.end(); ++it) {
    const auto x = Reader::AsDouble(it.value());
    if (!x) r.Fail("values." + it.key(), "expected a number");
    s.values[it.key()] = *x;
  }
  return s;
}

template <typename Fn>
auto Guarded(const std::string& where, Fn fn) -> decltype(fn()) {
  try {
    return fn();
  } catch (const json::exception& e) {
    throw InputError(where + ": " + e.what() + " (the database is damaged or of another format)");
  }
}

}  // namespace

json PushToJson(const PushRecord& p, Doubles d) {
  json e = {{"fault", p.fault},
            {"t_s", Num(p.t_s, d)},
            {"duration_s", Num(p.duration_s, d)},
            {"force_N", {Num(p.force_N[0], d), Num(p.force_N[1], d), Num(p.force_N[2], d)}},
            {"impulse_Ns", Num(p.impulse_Ns, d)},
            {"support", p.support},
            {"phase", Num(p.phase, d)},
            {"step", p.step}};
  if (p.plant_support) e["plant_support"] = *p.plant_support;
  if (p.plant_step) e["plant_step"] = *p.plant_step;
  if (p.profile) e["profile"] = *p.profile;
  if (p.envelope_k) e["envelope_k"] = Num(*p.envelope_k, d);
  return e;
}

json ParamsToJson(const EpisodeParams& p, Doubles d) {
  json j = json::object();
  if (p.drawn || !p.pushes.empty()) {
    json pushes = json::array();
    for (const PushRecord& x : p.pushes) pushes.push_back(PushToJson(x, d));
    j["pushes"] = std::move(pushes);
  }
  if (!p.faults.empty()) {
    json faults = json::array();
    for (const FaultRecord& f : p.faults) faults.push_back(FaultToJson(f, d));
    j["faults"] = std::move(faults);
  }
  if (p.sweep) {
    json values = json::object();
    for (const auto& [name, v] : p.sweep->values) values[name] = Num(v, d);
    j["sweep"] = {{"point", p.sweep->point}, {"episode", p.sweep->episode}, {"values", std::move(values)}};
  }
  return j;
}

json FiguresToJson(const EpisodeFigures& f, Doubles d) {
  json fig = json::object();
  if (f.measured) {
    fig["mean_step_time_s"] = OptNum(f.mean_step_time_s, d);
    fig["com_displacement_W_m"] = {Num(f.com_displacement_W_m[0], d), Num(f.com_displacement_W_m[1], d)};
    fig["mean_speed_mps"] = Num(f.mean_speed_mps, d);
    fig["heading_change_rad"] = Num(f.heading_change_rad, d);
    fig["integrator_steps"] = f.integrator_steps;
    fig["rhs_evaluations"] = f.rhs_evaluations;
  }
  if (f.error) fig["error"] = *f.error;
  return fig;
}

json OriginToJson(const std::optional<EpisodeOrigin>& o) {
  if (!o) return nullptr;
  json j = o->fields.is_object() ? o->fields : json::object();
  j["kind"] = o->kind;
  if (o->index) j["index"] = *o->index;
  return j;
}

EpisodeParams ParamsFromJson(const json& j, const std::string& where) {
  return Guarded(where, [&] {
    const Reader r(j, where);
    EpisodeParams p;
    p.drawn = r.Has("pushes");
    if (p.drawn) {
      const json& pushes = r.Array("pushes");
      for (std::size_t i = 0; i < pushes.size(); ++i)
        p.pushes.push_back(PushFromJson(Reader(pushes[i], where, r.Sub("pushes", i))));
    }
    if (r.Has("faults")) {
      const json& faults = r.Array("faults");
      for (std::size_t i = 0; i < faults.size(); ++i) p.faults.push_back(FaultFromJson(Reader(faults[i], where, r.Sub("faults", i))));
    }
    if (r.Has("sweep")) p.sweep = SweepFromJson(Reader(r.At("sweep"), where, "sweep."));
    return p;
  });
}

EpisodeFigures FiguresFromJson(const json& j, const std::string& where) {
  return Guarded(where, [&] {
    const Reader r(j, where);
    EpisodeFigures f;
    f.measured = r.Has("com_displacement_W_m");
    if (f.measured) {
      f.mean_step_time_s = r.OptDouble("mean_step_time_s");
      f.com_displacement_W_m = r.Fixed<2>("com_displacement_W_m");
      f.mean_speed_mps = r.Double("mean_speed_mps");
      f.heading_change_rad = r.Double("heading_change_rad");
      f.integrator_steps = r.Int("integrator_steps");
      f.rhs_evaluations = r.Int("rhs_evaluations");
    }
    if (r.Has("error")) f.error = r.String("error");
    return f;
  });
}

std::optional<EpisodeOrigin> OriginFromJson(const json& j, const std::string& where) {
  if (j.is_null()) return std::nullopt;
  return Guarded(where, [&] {
    const Reader r(j, where);
    EpisodeOrigin o;
    o.kind = r.String("kind");
    o.fields = j;
    o.fields.erase("kind");
    if (o.IsSampled() && r.Has("index")) {
      o.index = r.Int("index");
      o.fields.erase("index");
    }
    return o;
  });
}

json JsonFromText(const std::string& text, const std::string& where) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(where + " is not valid JSON (the database is damaged): " + e.what());
  }
}

std::string ParamsText(const EpisodeParams& p) { return ParamsToJson(p).dump(); }
std::string FiguresText(const EpisodeFigures& f) { return FiguresToJson(f).dump(); }
std::string OriginText(const std::optional<EpisodeOrigin>& o) { return OriginToJson(o).dump(); }

EpisodeParams ParamsFromText(const std::string& text, const std::string& where) {
  return ParamsFromJson(JsonFromText(text, where), where);
}
EpisodeFigures FiguresFromText(const std::string& text, const std::string& where) {
  return FiguresFromJson(JsonFromText(text, where), where);
}
std::optional<EpisodeOrigin> OriginFromText(const std::string& text, const std::string& where) {
  return OriginFromJson(JsonFromText(text, where), where);
}

const char* FaultTallySql() {
  return "SELECT json_extract(f.value, '$.fault') AS i, "
         "SUM(json_extract(f.value, '$.present')), "
         "SUM(json_extract(f.value, '$.t_active_s') IS NOT NULL), "
         "MAX(COALESCE(json_extract(f.value, '$.max_abs_effect'), 0.0)) "
         "FROM episodes, json_each(episodes.params_json, '$.faults') AS f "
         "GROUP BY i ORDER BY i";
}

// ---- the whole record ----

namespace {

json VerdictsToJson(const std::vector<Verdict>& verdicts, Doubles d) {
  json vs = json::array();
  for (const Verdict& v : verdicts) {
    json o;
    o["id"] = v.requirement_id;
    o["monitor"] = v.monitor;
    o["unit"] = v.unit;
    o["passed"] = v.passed;
    // Export: an infinite margin (never sampled) is null.
    o["worst_margin"] = d == Doubles::kWire ? Num(v.worst_margin, d)
                                            : std::isfinite(v.worst_margin) ? json(v.worst_margin) : json(nullptr);
    o["t_worst_s"] = Num(v.t_worst_s, d);
    o["first_violation_s"] = OptNum(v.first_violation_s, d);
    o["violation_duration_s"] = Num(v.violation_duration_s, d);
    o["undefined_duration_s"] = Num(v.undefined_duration_s, d);
    o["char_scale"] = Num(v.char_scale, d);
    o["n_samples"] = v.n_samples;
    o["reason"] = v.reason;
    vs.push_back(std::move(o));
  }
  return vs;
}

std::vector<Verdict> VerdictsFromWire(const json& vs, const std::string& where) {
  std::vector<Verdict> out;
  if (!vs.is_array()) throw InputError(where + ": key 'verdicts': expected a list");
  for (std::size_t i = 0; i < vs.size(); ++i) {
    const Reader o(vs[i], where, "verdicts[" + std::to_string(i) + "].");
    Verdict v;
    v.requirement_id = o.String("id");
    v.monitor = o.String("monitor");
    v.unit = o.String("unit");
    v.passed = o.Bool("passed");
    v.worst_margin = o.Double("worst_margin");
    v.t_worst_s = o.Double("t_worst_s");
    v.first_violation_s = o.OptDouble("first_violation_s");
    v.violation_duration_s = o.Double("violation_duration_s");
    v.undefined_duration_s = o.Double("undefined_duration_s");
    v.char_scale = o.Double("char_scale");
    v.n_samples = static_cast<long>(o.Int("n_samples"));
    v.reason = o.String("reason");
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace

json ResultToJson(const EpisodeResult& r) {
  json j;
  j["index"] = r.index;
  j["seed"] = r.seed;
  j["params"] = ParamsToJson(r.params);
  j["fell"] = r.fell;
  j["t_fall_s"] = r.t_fall_s ? json(*r.t_fall_s) : json(nullptr);
  j["fall_reason"] = r.fall_reason;
  j["status"] = StatusName(r.status);
  j["steps"] = r.steps;
  j["sim_time_s"] = r.sim_time_s;
  j["terminated_early"] = r.terminated_early;
  j["figures"] = FiguresToJson(r.figures);
  j["verdicts"] = VerdictsToJson(r.verdicts, Doubles::kPlain);
  // A chosen (not sampled) episode says what chose it and what it ran; a sampled one is a pure
  // function of its index, and its export is what it has always been.
  if (r.origin && !r.origin->IsSampled()) {
    j["origin"] = OriginToJson(r.origin);
    j["scenario"] = r.scenario;
  }
  return j;
}

json ResultToWire(const EpisodeResult& r) {
  constexpr Doubles w = Doubles::kWire;
  return {{"index", r.index},
          {"seed", r.seed},
          {"params", ParamsToJson(r.params, w)},
          {"fell", r.fell},
          {"t_fall_s", OptNum(r.t_fall_s, w)},
          {"fall_reason", r.fall_reason},
          {"status", StatusName(r.status)},
          {"steps", r.steps},
          {"sim_time_s", Num(r.sim_time_s, w)},
          {"terminated_early", r.terminated_early},
          {"figures", FiguresToJson(r.figures, w)},
          {"verdicts", VerdictsToJson(r.verdicts, w)},
          {"wall_time_s", Num(r.wall_time_s, w)},
          {"origin", OriginToJson(r.origin)},
          {"scenario", r.scenario}};
}

EpisodeResult ResultFromWire(const json& j) {
  const std::string where = "episode result received";
  return Guarded(where, [&] {
    const Reader o(j, where);
    EpisodeResult r;
    r.index = o.Int("index");
    r.seed = j.at("seed").get<std::uint64_t>();
    r.params = ParamsFromJson(o.At("params"), where + " (params)");
    r.fell = o.Bool("fell");
    r.t_fall_s = o.OptDouble("t_fall_s");
    r.fall_reason = o.String("fall_reason");
    r.status = StatusFromText(o.String("status"), where);
    r.steps = o.Int("steps");
    r.sim_time_s = o.Double("sim_time_s");
    r.terminated_early = o.Bool("terminated_early");
    r.figures = FiguresFromJson(o.At("figures"), where + " (figures)");
    r.verdicts = VerdictsFromWire(o.At("verdicts"), where);
    r.wall_time_s = o.Double("wall_time_s");
    r.origin = OriginFromJson(o.At("origin"), where + " (origin)");
    r.scenario = o.At("scenario");
    return r;
  });
}

}  // namespace gaitproof
