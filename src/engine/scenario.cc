#include "engine/scenario.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/campaign.h"
#include "engine/faults.h"

namespace gaitproof {

namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

/// Slack of a range check: values that went through a polar-to-Cartesian round trip (or a
/// JSON round trip of a derived quantity) may sit a few ulps outside the closed support.
double Slack(double lo, double hi) {
  double m = 1.0;
  if (std::isfinite(lo)) m = std::max(m, std::abs(lo));
  if (std::isfinite(hi)) m = std::max(m, std::abs(hi));
  return 1e-9 * m;
}

std::string Num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

ParameterRange RangeOf(std::string key, const Distribution& d, std::string unit) {
  ParameterRange r;
  r.key = std::move(key);
  r.lo = d.Min();
  r.hi = d.Max();
  r.unit = std::move(unit);
  if (const auto* c = std::get_if<dist::Choice>(&d.law)) r.choices = c->values;
  r.distribution = d.KindName();
  if (const auto* n = std::get_if<dist::Normal>(&d.law)) {
    r.mean = n->mean;
    r.std = n->std;
  }
  return r;
}

[[noreturn]] void Refuse(const std::string& origin, const std::string& key, const std::string& what) {
  throw InputError(origin + ": scenario: '" + key + "': " + what);
}

void CheckIn(const ParameterRange& r, double v, const std::string& origin, const std::string& key) {
  if (!std::isfinite(v)) Refuse(origin, key, "expected a finite number");
  if (r.Contains(v)) return;
  std::string support;
  if (!r.choices.empty()) {
    for (double c : r.choices) support += (support.empty() ? "" : ", ") + Num(c);
    support = "one of {" + support + "}";
  } else if (r.Fixed()) {
    support = "the campaign's fixed value " + Num(r.lo);
  } else {
    support = "[" + Num(r.lo) + ", " + Num(r.hi) + "]";
  }
  Refuse(origin, key, Num(v) + " " + r.unit + " is outside " + support + " (the support of the campaign's " +
                          (r.Fixed() ? "value" : "distribution") + " for '" + r.key + "')");
}

/// The campaign distributions of a channel fault's values, one per value (dimension as
/// DrawChannelFault's), with their units.
std::vector<ParameterRange> ChannelRanges(const FaultSpec& f, std::size_t i, std::size_t dimension) {
  const std::string base = "faults[" + std::to_string(i) + "].value";
  std::vector<ParameterRange> out;
  auto vec = [&](const VectorDistribution& v, const std::string& unit) {
    const std::size_t n = v.broadcast ? dimension : v.components.size();
    for (std::size_t j = 0; j < n; ++j) {
      out.push_back(RangeOf(base + "[" + std::to_string(j) + "]", v.broadcast ? v.components.front() : v.components[j],
                            unit));
      out.back().broadcast = v.broadcast && n > 1;
    }
  };
  std::visit(Overloaded{[&](const fault::Bias& b) { vec(b.offset, "channel units"); },
                        [&](const fault::Scale& m) { vec(m.factor, "1"); },
                        [&](const fault::Noise& n) { vec(n.std, "channel units"); },
                        [&](const fault::Delay& d) { out.push_back(RangeOf(base + "[0]", d.delay_s, "s")); },
                        [&](const fault::Intermittent& m) {
                          out.push_back(RangeOf(base + "[0]", m.period_s, "s"));
                          out.push_back(RangeOf(base + "[1]", m.duty, "1"));
                        },
                        [](const auto&) {}},
             f.params);
  return out;
}

std::size_t ChannelDimension(const FaultSpec& f) {
  const EngineChannel* ch = FindEngineChannel(f.channel);
  return ch ? ch->dimension : 1;
}

}  // namespace

bool ParameterRange::Contains(double v) const {
  if (!choices.empty()) {
    for (double c : choices)
      if (std::abs(v - c) <= Slack(c, c)) return true;
    return false;
  }
  const double s = Slack(lo, hi);
  return v >= lo - s && v <= hi + s;
}

// ---------------------------------------------------------------------------------------------
// The pure transforms (used by both sources).

Vec3 PolarForce(double peak_N, double azimuth_rad, double elevation_rad) {
  return peak_N * Vec3(std::cos(elevation_rad) * std::cos(azimuth_rad),
                       std::cos(elevation_rad) * std::sin(azimuth_rad), std::sin(elevation_rad));
}

double PeakForForImpulse(double impulse_Ns, double duration_s, const std::string& profile) {
  const double shape = profile == "half_sine" ? 2.0 / M_PI : 1.0;
  return impulse_Ns / (shape * duration_s);
}

double PushImpulse(const PushValues& v) {
  // Evaluated in this order since the first format: exported impulses stay bit for bit.
  if (v.profile == "half_sine") return v.force_W.norm() * v.duration_s * 2.0 / M_PI;
  return v.force_W.norm() * v.duration_s;
}

std::vector<Push> PushPieces(const PushValues& v, double t_start_s) {
  std::vector<Push> pieces;
  if (v.profile == "half_sine") {
    // Eight constant pieces at the sine's midpoints, scaled to the exact half-sine impulse.
    constexpr int kPieces = 8;
    double sum = 0.0;
    for (int j = 0; j < kPieces; ++j) sum += std::sin(M_PI * (j + 0.5) / kPieces);
    const double scale = (2.0 / M_PI) * kPieces / sum;
    const double dt = v.duration_s / kPieces;
    for (int j = 0; j < kPieces; ++j) {
      Push piece;
      piece.t_start_s = t_start_s + j * dt;
      piece.duration_s = dt;
      piece.force_W = v.force_W * (scale * std::sin(M_PI * (j + 0.5) / kPieces));
      pieces.push_back(piece);
    }
  } else {
    Push whole;
    whole.t_start_s = t_start_s;
    whole.duration_s = v.duration_s;
    whole.force_W = v.force_W;
    pieces.push_back(whole);
  }
  return pieces;
}

// ---------------------------------------------------------------------------------------------
// Sources.

NoiseKey SampledFaults::Noise() const { return {c_.seed, static_cast<std::uint64_t>(index_)}; }

bool SampledFaults::Present(std::size_t i) {
  const double p = c_.faults[i].probability;
  if (p >= 1.0) return true;
  RandomStream rng(c_.seed, static_cast<std::uint64_t>(index_), "fault/" + std::to_string(i) + "/present");
  return rng.Uniform01() < p;
}

std::vector<double> SampledFaults::ChannelValues(std::size_t i, std::size_t dimension) {
  RandomStream rng(c_.seed, static_cast<std::uint64_t>(index_), "fault/" + std::to_string(i) + "/params");
  return std::visit(Overloaded{[&](const fault::Bias& b) { return b.offset.Sample(rng, dimension); },
                               [&](const fault::Scale& m) { return m.factor.Sample(rng, dimension); },
                               [&](const fault::Noise& n) { return n.std.Sample(rng, dimension); },
                               [&](const fault::Delay& d) { return std::vector<double>{d.delay_s.Sample(rng)}; },
                               [&](const fault::Intermittent& m) {
                                 const double period = m.period_s.Sample(rng);
                                 return std::vector<double>{period, m.duty.Sample(rng)};
                               },
                               [](const auto&) { return std::vector<double>{}; }},
                    c_.faults[i].params);
}

std::optional<PushOccurrence> SampledFaults::TriggeredPush(std::size_t i, std::int64_t k) {
  const fault::Push& f = c_.faults[i].push();
  // The draw order is that of the first campaign format: exports stay bit for bit.
  RandomStream rng(c_.seed, static_cast<std::uint64_t>(index_), "fault/" + std::to_string(i) + "/" + std::to_string(k));
  PushOccurrence o;
  o.values.profile = f.profile;
  if (f.impulse_envelope) {
    // Direction, phase, k, pulse: the impulse k times the envelope's boundary at that cell,
    // starting at that phase of the step the trigger fired in (the envelope's own push).
    const EnvelopeImpulse& e = *f.impulse_envelope;
    const double dir_deg = f.direction_deg->Sample(rng);
    const double phase = e.Phase().Sample(rng);
    const double k_env = e.k.Sample(rng);
    o.values.duration_s = f.pulse_s.Sample(rng);
    const double J = k_env * e.grid.Boundary(dir_deg, phase);
    o.values.force_W = PolarForce(PeakForForImpulse(J, o.values.duration_s, f.profile), dir_deg * M_PI / 180.0, 0.0);
    o.values.envelope_k = k_env;
    o.start.kind = PushStart::Kind::kPhase;
    o.start.phase = phase;
  } else if (f.magnitude_N || f.impulse_Ns) {
    const double m = f.magnitude_N ? f.magnitude_N->Sample(rng) : f.impulse_Ns->Sample(rng);
    const double az = f.direction_deg->Sample(rng) * M_PI / 180.0;
    const double el = f.elevation_deg ? f.elevation_deg->Sample(rng) * M_PI / 180.0 : 0.0;
    o.values.duration_s = f.pulse_s.Sample(rng);
    const double peak = f.impulse_Ns ? PeakForForImpulse(m, o.values.duration_s, f.profile) : m;
    o.values.force_W = PolarForce(peak, az, el);
  } else {
    o.values.force_W = Vec3(f.force_N.x.Sample(rng), f.force_N.y.Sample(rng), f.force_N.z.Sample(rng));
    o.values.duration_s = f.pulse_s.Sample(rng);
  }
  return o;
}

ExplicitFaults::ExplicitFaults(const Campaign& c, const Scenario& s) : s_(s) {
  GP_CHECK(s.faults.size() == c.faults.size(), "scenario has " << s.faults.size() << " fault draws, campaign "
                                                                << c.faults.size());
  triggered_.resize(s.faults.size());
  for (std::size_t i = 0; i < s.faults.size(); ++i)
    for (std::size_t k = 0; k < s.faults[i].pushes.size(); ++k)
      if (!s.faults[i].pushes[k].start.Independent()) triggered_[i].push_back(k);
}

std::optional<PushOccurrence> ExplicitFaults::TriggeredPush(std::size_t i, std::int64_t k) {
  const auto& t = triggered_[i];
  if (k < 0 || static_cast<std::size_t>(k) >= t.size()) return std::nullopt;
  return s_.faults[i].pushes[t[static_cast<std::size_t>(k)]];
}

std::vector<PushOccurrence> ExplicitFaults::IndependentPushes(std::size_t i) {
  std::vector<PushOccurrence> out;
  for (const auto& o : s_.faults[i].pushes)
    if (o.start.Independent()) out.push_back(o);
  return out;
}

// ---------------------------------------------------------------------------------------------
// JSON.

nlohmann::json ScenarioToJson(const Scenario& s) {
  nlohmann::json faults = nlohmann::json::array();
  for (const FaultDraw& d : s.faults) {
    nlohmann::json f = {{"present", d.present}};
    if (!d.value.empty()) f["value"] = d.value;
    if (!d.pushes.empty()) {
      nlohmann::json pushes = nlohmann::json::array();
      for (const PushOccurrence& o : d.pushes) {
        nlohmann::json p = {{"force_N", {o.values.force_W.x(), o.values.force_W.y(), o.values.force_W.z()}},
                            {"duration_s", o.values.duration_s},
                            {"profile", o.values.profile}};
        if (o.values.envelope_k) p["envelope_k"] = *o.values.envelope_k;
        switch (o.start.kind) {
          case PushStart::Kind::kTrigger: break;
          case PushStart::Kind::kPhase: p["start"] = {{"phase", o.start.phase}}; break;
          case PushStart::Kind::kAtTime: p["start"] = {{"at_s", o.start.t_s}}; break;
          case PushStart::Kind::kStepPhase:
            p["start"] = {{"step", o.start.step}, {"phase", o.start.phase}};
            break;
        }
        pushes.push_back(std::move(p));
      }
      f["pushes"] = std::move(pushes);
    }
    faults.push_back(std::move(f));
  }
  return {{"noise", {{"seed", s.noise.seed}, {"index", s.noise.index}}}, {"faults", std::move(faults)}};
}

namespace {

/// Strict readers over a JSON scenario: unknown keys and wrong types are refused by name.
struct Reader {
  const std::string& origin;

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const { Refuse(origin, key, what); }

  void OnlyKeys(const nlohmann::json& j, const std::string& key, std::initializer_list<const char*> keys) const {
    if (!j.is_object()) Fail(key, "expected an object");
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool known = false;
      std::string list;
      for (const char* k : keys) {
        known = known || it.key() == k;
        list += (list.empty() ? "" : ", ") + std::string(k);
      }
      if (!known) Fail(key.empty() ? it.key() : key + "." + it.key(), "unknown key (expected one of: " + list + ")");
    }
  }
  double Number(const nlohmann::json& j, const std::string& key) const {
    if (!j.is_number()) Fail(key, "expected a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) Fail(key, "expected a finite number");
    return v;
  }
  std::uint64_t Unsigned(const nlohmann::json& j, const std::string& key) const {
    if (!j.is_number_unsigned() && !(j.is_number_integer() && j.get<std::int64_t>() >= 0))
      Fail(key, "expected an integer >= 0");
    return j.get<std::uint64_t>();
  }
};

}  // namespace

Scenario ScenarioFromJson(const nlohmann::json& j, const std::string& origin) {
  const Reader rd{origin};
  rd.OnlyKeys(j, "", {"noise", "faults"});
  Scenario s;
  if (j.contains("noise")) {
    const auto& n = j["noise"];
    rd.OnlyKeys(n, "noise", {"seed", "index"});
    if (n.contains("seed")) s.noise.seed = rd.Unsigned(n["seed"], "noise.seed");
    if (n.contains("index")) s.noise.index = rd.Unsigned(n["index"], "noise.index");
  }
  if (!j.contains("faults") || !j["faults"].is_array()) rd.Fail("faults", "expected a list (one entry per fault of the campaign)");
  const auto& fs = j["faults"];
  for (std::size_t i = 0; i < fs.size(); ++i) {
    const std::string key = "faults[" + std::to_string(i) + "]";
    const auto& f = fs[i];
    rd.OnlyKeys(f, key, {"present", "value", "pushes"});
    FaultDraw d;
    if (f.contains("present")) {
      if (!f["present"].is_boolean()) rd.Fail(key + ".present", "expected true or false");
      d.present = f["present"].get<bool>();
    }
    if (f.contains("value")) {
      if (!f["value"].is_array()) rd.Fail(key + ".value", "expected a list of numbers");
      for (std::size_t v = 0; v < f["value"].size(); ++v)
        d.value.push_back(rd.Number(f["value"][v], key + ".value[" + std::to_string(v) + "]"));
    }
    if (f.contains("pushes")) {
      if (!f["pushes"].is_array()) rd.Fail(key + ".pushes", "expected a list of push occurrences");
      for (std::size_t k = 0; k < f["pushes"].size(); ++k) {
        const std::string pk = key + ".pushes[" + std::to_string(k) + "]";
        const auto& p = f["pushes"][k];
        rd.OnlyKeys(p, pk, {"force_N", "duration_s", "profile", "start", "envelope_k"});
        PushOccurrence o;
        if (!p.contains("force_N") || !p["force_N"].is_array() || p["force_N"].size() != 3)
          rd.Fail(pk + ".force_N", "expected [x, y, z] in newtons");
        o.values.force_W = Vec3(rd.Number(p["force_N"][0], pk + ".force_N.x"), rd.Number(p["force_N"][1], pk + ".force_N.y"),
                                rd.Number(p["force_N"][2], pk + ".force_N.z"));
        if (!p.contains("duration_s")) rd.Fail(pk + ".duration_s", "expected the pulse length in seconds");
        o.values.duration_s = rd.Number(p["duration_s"], pk + ".duration_s");
        if (p.contains("profile")) {
          if (!p["profile"].is_string()) rd.Fail(pk + ".profile", "expected rect or half_sine");
          o.values.profile = p["profile"].get<std::string>();
          if (o.values.profile != "rect" && o.values.profile != "half_sine")
            rd.Fail(pk + ".profile", "expected rect or half_sine, got '" + o.values.profile + "'");
        }
        if (p.contains("envelope_k")) o.values.envelope_k = rd.Number(p["envelope_k"], pk + ".envelope_k");
        if (p.contains("start")) {
          const auto& st = p["start"];
          const std::string sk = pk + ".start";
          rd.OnlyKeys(st, sk, {"at_s", "phase", "step"});
          if (st.contains("at_s")) {
            if (st.contains("phase") || st.contains("step"))
              rd.Fail(sk, "expected {at_s}, {phase} or {step, phase}, not a mix");
            o.start.kind = PushStart::Kind::kAtTime;
            o.start.t_s = rd.Number(st["at_s"], sk + ".at_s");
          } else if (st.contains("phase")) {
            o.start.phase = rd.Number(st["phase"], sk + ".phase");
            o.start.kind = PushStart::Kind::kPhase;
            if (st.contains("step")) {
              o.start.kind = PushStart::Kind::kStepPhase;
              o.start.step = static_cast<std::int64_t>(rd.Unsigned(st["step"], sk + ".step"));
            }
          } else if (st.contains("step")) {
            rd.Fail(sk + ".phase", "a start at a step needs its phase");
          }
        }
        d.pushes.push_back(std::move(o));
      }
    }
    s.faults.push_back(std::move(d));
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// The box and validation.

nlohmann::json FaultBox::ToJson() const {
  nlohmann::json r = nlohmann::json::array();
  for (const auto& p : ranges) {
    nlohmann::json e = {{"key", p.key}, {"unit", p.unit}};
    e["lo"] = std::isfinite(p.lo) ? nlohmann::json(p.lo) : nlohmann::json(nullptr);
    e["hi"] = std::isfinite(p.hi) ? nlohmann::json(p.hi) : nlohmann::json(nullptr);
    if (!p.choices.empty()) e["choices"] = p.choices;
    r.push_back(std::move(e));
  }
  nlohmann::json j = {{"fault", fault}, {"channel", channel}, {"type", type}, {"optional", optional}, {"ranges", r}};
  if (push) j["push_form"] = push_form;
  return j;
}

std::vector<FaultBox> SearchBox(const Campaign& c) {
  std::vector<FaultBox> out;
  for (std::size_t i = 0; i < c.faults.size(); ++i) {
    const FaultSpec& f = c.faults[i];
    FaultBox b;
    b.fault = i;
    b.channel = f.channel;
    b.type = f.TypeName();
    b.optional = f.probability > 0.0 && f.probability < 1.0;
    b.push = f.IsPush();
    const std::string base = "faults[" + std::to_string(i) + "].pushes[k].";
    if (b.push) {
      const fault::Push& p = f.push();
      if (p.Polar()) {
        b.push_form = "polar";
        if (p.magnitude_N) b.ranges.push_back(RangeOf(base + "magnitude_N", *p.magnitude_N, "N"));
        if (p.impulse_Ns) b.ranges.push_back(RangeOf(base + "impulse_Ns", *p.impulse_Ns, "Ns"));
        if (p.impulse_envelope) {
          // Every impulse k·boundary can take: from the smallest k on the weakest cell to the
          // largest on the strongest.
          const EnvelopeImpulse& e = *p.impulse_envelope;
          b.ranges.push_back(RangeOf(base + "impulse_Ns",
                                     Distribution::Uniform(e.k.Min() * e.grid.Min(), e.k.Max() * e.grid.Max()), "Ns"));
        }
        b.ranges.push_back(RangeOf(base + "direction_deg", *p.direction_deg, "deg"));
        b.ranges.push_back(RangeOf(base + "elevation_deg", p.elevation_deg ? *p.elevation_deg : Distribution::Fixed(0.0), "deg"));
      } else {
        b.push_form = "cartesian";
        b.ranges.push_back(RangeOf(base + "force_N.x", p.force_N.x, "N"));
        b.ranges.push_back(RangeOf(base + "force_N.y", p.force_N.y, "N"));
        b.ranges.push_back(RangeOf(base + "force_N.z", p.force_N.z, "N"));
      }
      b.ranges.push_back(RangeOf(base + "duration_s", p.pulse_s, "s"));
    } else {
      b.ranges = ChannelRanges(f, i, ChannelDimension(f));
    }
    out.push_back(std::move(b));
  }
  return out;
}

nlohmann::json SearchBoxJson(const Campaign& c) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& b : SearchBox(c)) j.push_back(b.ToJson());
  return j;
}

void ValidateScenario(const Campaign& c, const Scenario& s, const std::string& origin) {
  if (s.faults.size() != c.faults.size())
    Refuse(origin, "faults", "expected " + std::to_string(c.faults.size()) + " entries (one per fault of campaign '" +
                                 c.name + "'), got " + std::to_string(s.faults.size()));
  const std::vector<FaultBox> box = SearchBox(c);
  for (std::size_t i = 0; i < s.faults.size(); ++i) {
    const FaultSpec& f = c.faults[i];
    const FaultDraw& d = s.faults[i];
    const std::string key = "faults[" + std::to_string(i) + "]";
    if (f.probability >= 1.0 && !d.present)
      Refuse(origin, key + ".present", "the campaign's fault has probability 1: it is present in every episode");
    if (f.probability <= 0.0 && d.present)
      Refuse(origin, key + ".present", "the campaign's fault has probability 0: it is never present");
    if (!d.present) {
      if (!d.value.empty() || !d.pushes.empty()) Refuse(origin, key, "an absent fault takes no values or pushes");
      continue;
    }
    if (!f.IsPush()) {
      if (!d.pushes.empty()) Refuse(origin, key + ".pushes", "fault '" + f.channel + " " + f.TypeName() + "' is not a push");
      const auto& ranges = box[i].ranges;
      if (d.value.size() != ranges.size())
        Refuse(origin, key + ".value", "expected " + std::to_string(ranges.size()) + " values for a '" + f.TypeName() +
                                           "' fault on '" + f.channel + "', got " + std::to_string(d.value.size()));
      for (std::size_t j = 0; j < ranges.size(); ++j)
        CheckIn(ranges[j], d.value[j], origin, key + ".value[" + std::to_string(j) + "]");
      continue;
    }
    if (!d.value.empty()) Refuse(origin, key + ".value", "a push takes pushes, not values");
    const auto& r = box[i].ranges;
    for (std::size_t k = 0; k < d.pushes.size(); ++k) {
      const PushOccurrence& o = d.pushes[k];
      const std::string pk = key + ".pushes[" + std::to_string(k) + "]";
      const Vec3& F = o.values.force_W;
      for (int a = 0; a < 3; ++a)
        if (!std::isfinite(F[a])) Refuse(origin, pk + ".force_N", "expected finite components");
      if (!(o.values.duration_s > 0.0) || !std::isfinite(o.values.duration_s))
        Refuse(origin, pk + ".duration_s", "expected a pulse length > 0 s, got " + Num(o.values.duration_s));
      if (o.values.profile != "rect" && o.values.profile != "half_sine")
        Refuse(origin, pk + ".profile", "expected rect or half_sine");
      CheckIn(r.back(), o.values.duration_s, origin, pk + ".duration_s");
      if (box[i].push_form == "cartesian") {
        CheckIn(r[0], F.x(), origin, pk + ".force_N.x");
        CheckIn(r[1], F.y(), origin, pk + ".force_N.y");
        CheckIn(r[2], F.z(), origin, pk + ".force_N.z");
      } else {
        const double peak = F.norm();
        CheckIn(r[0], f.push().ByImpulse() ? PushImpulse(o.values) : peak, origin,
                pk + (f.push().ByImpulse() ? ".impulse_Ns" : ".magnitude_N"));
        if (peak > 0.0) {
          // Direction: the azimuth may be given in any turn of the campaign's range.
          const double az = std::atan2(F.y(), F.x()) * kDegPerRad;
          const ParameterRange& dir = r[1];
          bool in = false;
          for (int turn = -2; turn <= 2 && !in; ++turn) in = dir.Contains(az + 360.0 * turn);
          if (!in) CheckIn(dir, az, origin, pk + ".direction_deg");
          CheckIn(r[2], std::asin(std::clamp(F.z() / peak, -1.0, 1.0)) * kDegPerRad, origin, pk + ".elevation_deg");
        }
      }
      const PushStart& st = o.start;
      if (st.kind == PushStart::Kind::kPhase || st.kind == PushStart::Kind::kStepPhase) {
        if (!(st.phase >= 0.0 && st.phase < 1.0))
          Refuse(origin, pk + ".start.phase", "expected a phase in [0, 1) (a fraction of the nominal step time), got " + Num(st.phase));
      }
      if (st.kind == PushStart::Kind::kStepPhase && st.step < 0)
        Refuse(origin, pk + ".start.step", "expected a step count >= 0");
      if (st.kind == PushStart::Kind::kAtTime && !(st.t_s >= 0.0 && st.t_s < c.duration_s))
        Refuse(origin, pk + ".start.at_s", "expected a start time in [0, " + Num(c.duration_s) + ") s (the episode), got " + Num(st.t_s));
    }
  }
}

}  // namespace gaitproof
