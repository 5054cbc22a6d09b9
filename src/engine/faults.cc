#include "engine/faults.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/fault_signal.h"
#include "engine/plants.h"
#include "engine/scenario.h"
#include "store/store.h"

namespace gaitproof {

const std::vector<EngineChannel>& EngineChannels() {
  static const std::vector<EngineChannel> kChannels = {
      {"feedback.com", 4, "(c_x, c_y, v_x, v_y) in {W}", Seam::kFeedbackCom},
      {"command.zmp", 2, "(x_offset, y_offset) in {A}", Seam::kCommandZmp},
      {"command.step", 3, "(L_x, L_y, yaw) in {A}", Seam::kCommandStep},
  };
  return kChannels;
}

const EngineChannel* FindEngineChannel(const std::string& name) {
  for (const auto& ch : EngineChannels())
    if (ch.name == name) return &ch;
  return nullptr;
}

namespace {

[[noreturn]] void Fail(const std::string& origin, const std::string& key, const std::string& what) {
  throw InputError(origin + ": key '" + key + "': " + what);
}

bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

void CheckVector(const VectorDistribution& v, const std::string& origin, const std::string& key,
                 std::size_t dimension) {
  if (v.broadcast || dimension == 0) return;
  if (v.components.size() != dimension)
    Fail(origin, key, "expected one value or a list of " + std::to_string(dimension) + " (the channel's components)");
}

/// An envelope-relative push (EnvelopeImpulse): its k, its phase, its pulse and its trigger
/// as the envelope's definition needs them.
void ValidateEnvelopePush(const FaultSpec& fs, const std::string& origin, const std::string& key) {
  const fault::Push& f = fs.push();
  const EnvelopeImpulse& e = *f.impulse_envelope;
  const std::string ek = key + ".impulse_envelope";
  if (!(e.k.Min() >= 0.0)) Fail(origin, ek + ".k", "expected multiples k >= 0 of the envelope's boundary");
  const Distribution phase = e.Phase();
  if (!(phase.Min() >= 0.0 && phase.Max() < 1.0))
    Fail(origin, ek + ".phase", "expected phases in [0, 1) (fractions of the nominal step time after the exchange)");
  if (f.elevation_deg) Fail(origin, key + ".elevation_deg", "an envelope's pushes are horizontal: impulse_envelope takes no elevation_deg");
  std::ostringstream os;
  os.precision(10);
  os << e.grid.duration_s;
  if (!(f.pulse_s.Min() == f.pulse_s.Max() && std::abs(f.pulse_s.Min() - e.grid.duration_s) <= 1e-12))
    Fail(origin, key + ".pulse_s", "expected the fixed pulse length the envelope was measured with, " + os.str() + " s");
  const TriggerSpec& t = fs.trigger;
  if (t.HasGaitCondition() || (t.every != TriggerSpec::Every::kStep && t.every != TriggerSpec::Every::kGaitCycle))
    Fail(origin, key + ".trigger",
         "an envelope-relative push starts at a phase of the step its trigger fires in: expected every: step or every: gait_cycle");
}

/// A push fault's trigger form and parameters.
void ValidatePush(const Campaign& c, const FaultSpec& fs, const std::string& origin, const std::string& key) {
  const TriggerSpec& t = fs.trigger;
  const fault::Push& f = fs.push();
  const int forms = (t.at_s ? 1 : 0) + (t.every != TriggerSpec::Every::kNone ? 1 : 0) + (t.HasGaitCondition() ? 1 : 0);
  if (forms != 1)
    Fail(origin, key + ".trigger", "expected exactly one of at_s, every, or a gait state (step, support, phase)");
  if (t.every == TriggerSpec::Every::kPeriod && !(t.period_s > 0.0))
    Fail(origin, key + ".trigger.period_s", "expected a positive period with every: period");
  if (!(f.pulse_s.Min() > 0.0)) Fail(origin, key + ".pulse_s", "expected a positive pulse length");
  const bool polar = f.Polar();
  const bool force_given = ToJson(f.force_N) != ToJson(Vec3Distribution{});
  if (f.magnitude_N && f.impulse_Ns) Fail(origin, key + ".impulse_Ns", "expected magnitude_N or impulse_Ns, not both");
  if (f.impulse_envelope && (f.magnitude_N || f.impulse_Ns))
    Fail(origin, key + ".impulse_envelope", "expected one of magnitude_N, impulse_Ns or impulse_envelope");
  if (polar && force_given)
    Fail(origin, key + ".force_N", "expected force_N or magnitude_N/impulse_Ns/impulse_envelope with direction_deg, not both");
  if (polar && !f.direction_deg) Fail(origin, key, "magnitude_N / impulse_Ns / impulse_envelope need direction_deg");
  if (!polar && (f.direction_deg || f.elevation_deg))
    Fail(origin, key + ".direction_deg", "direction_deg needs magnitude_N or impulse_Ns");
  if (f.impulse_envelope) ValidateEnvelopePush(fs, origin, key);
  if (f.magnitude_N && f.magnitude_N->Min() < 0) Fail(origin, key + ".magnitude_N", "expected a magnitude >= 0");
  if (f.impulse_Ns && f.impulse_Ns->Min() < 0) Fail(origin, key + ".impulse_Ns", "expected an impulse >= 0");
  // A push beyond kMaxPushBodyWeights body weights (20 m·g, 942 N on the 4.8 kg GTX-III) is
  // a typo (a sign, a missing decimal point): a biped survives pushes of a fraction of its
  // weight, and the paper's are 0.2 m·g. Refusing it keeps a campaign in which every episode
  // falls for a trivial reason from passing as a robustness result.
  const double limit = kMaxPushBodyWeights * c.robot.spec.mass_kg * c.robot.spec.gravity_mps2;
  auto bound = [](const Distribution& d) {
    // An untruncated normal: a draw beyond 6 std has probability 2e-9.
    const auto* n = std::get_if<dist::Normal>(&d.law);
    if (n && !(std::isfinite(n->min) && std::isfinite(n->max)))
      return std::max(std::isfinite(n->min) ? std::abs(n->min) : std::abs(n->mean) + 6.0 * n->std,
                      std::isfinite(n->max) ? std::abs(n->max) : std::abs(n->mean) + 6.0 * n->std);
    return std::max(std::abs(d.Min()), std::abs(d.Max()));
  };
  auto refuse = [&](const std::string& k, double force, const std::string& what) {
    std::ostringstream os;
    os.precision(6);
    os << "expected pushes of at most " << kMaxPushBodyWeights << " body weights (" << kMaxPushBodyWeights
       << " x " << c.robot.spec.mass_kg << " kg x " << c.robot.spec.gravity_mps2 << " m/s^2 = " << limit
       << " N), got " << what << " " << force << " N";
    Fail(origin, k, os.str());
  };
  if (!polar) {
    const double fx = bound(f.force_N.x), fy = bound(f.force_N.y), fz = bound(f.force_N.z);
    for (const auto& [axis, v] : {std::make_pair("x", fx), std::make_pair("y", fy), std::make_pair("z", fz)})
      if (!(v <= limit)) refuse(key + ".force_N." + axis, v, "a component bound of");
    const double norm = std::sqrt(fx * fx + fy * fy + fz * fz);
    if (!(norm <= limit)) refuse(key + ".force_N", norm, "a force of up to");
  }
  if (f.magnitude_N && !(bound(*f.magnitude_N) <= limit))
    refuse(key + ".magnitude_N", bound(*f.magnitude_N), "a magnitude bound of");
  if (f.impulse_Ns) {
    const double peak = bound(*f.impulse_Ns) / f.pulse_s.Min() * (f.profile == "half_sine" ? 1.5707963267948966 : 1.0);
    if (!(peak <= limit)) refuse(key + ".impulse_Ns", peak, "an impulse over the shortest pulse_s of");
  }
  if (f.impulse_envelope) {
    const double J = bound(f.impulse_envelope->k) * f.impulse_envelope->grid.Max();
    const double peak = J / f.pulse_s.Min() * (f.profile == "half_sine" ? 1.5707963267948966 : 1.0);
    if (!(peak <= limit)) refuse(key + ".impulse_envelope.k", peak, "the largest k times the envelope's largest boundary over pulse_s:");
  }
}

}  // namespace

void ValidateFaults(const Campaign& c, const std::string& origin, Plant& probe) {
  if (c.faults.empty()) return;
  const std::vector<std::string> plant_channels = probe.FaultChannels();
  for (std::size_t i = 0; i < c.faults.size(); ++i) {
    const FaultSpec& f = c.faults[i];
    const std::string key = "faults[" + std::to_string(i) + "]";
    const EngineChannel* engine = FindEngineChannel(f.channel);
    const bool in_plant = Contains(plant_channels, f.channel);
    if (!engine && !in_plant) {
      std::string list;
      for (const auto& ch : plant_channels) list += (list.empty() ? "" : ", ") + ch;
      for (const auto& ch : EngineChannels()) list += ", " + ch.name;
      Fail(origin, key + ".channel",
           "plant '" + c.plant + "' has no fault channel '" + f.channel + "' (it declares: " + list + ")");
    }
    const bool push_channel = f.channel.rfind("push.", 0) == 0;
    if (push_channel != f.IsPush())
      Fail(origin, key + ".type",
           push_channel ? "channel '" + f.channel + "' takes only type 'push'"
                        : "type 'push' applies to push.* channels, not '" + f.channel + "'");
    // Parameters: those of the type, and no other.
    const std::string type = f.TypeName();
    if (!f.stray_keys.empty())
      Fail(origin, key + "." + f.stray_keys.front(), "fault type '" + type + "' takes no '" + f.stray_keys.front() + "'");
    if (!f.missing_keys.empty()) Fail(origin, key, "fault type '" + type + "' needs '" + f.missing_keys.front() + "'");

    const TriggerSpec& t = f.trigger;
    if (!(t.until_s > t.from_s)) Fail(origin, key + ".trigger.until_s", "expected until_s > from_s");
    if (!t.gait.phase.empty() && (t.gait.phase.size() != 2 || !(t.gait.phase[0] < t.gait.phase[1])))
      Fail(origin, key + ".trigger.phase", "expected [lo, hi] with lo < hi (fractions of the nominal step time)");
    if (f.IsPush()) {
      ValidatePush(c, f, origin, key);
      continue;
    }
    if (t.every != TriggerSpec::Every::kNone)
      Fail(origin, key + ".trigger.every",
           "'every' applies to pushes; a '" + type + "' fault acts over a window (from_s/at_s, until_s) "
           "gated by step, support or phase (use intermittent for an on/off fault)");
    if (t.at_s && t.from_s != 0.0) Fail(origin, key + ".trigger.at_s", "expected at_s or from_s, not both");
    const std::size_t dim = engine ? engine->dimension : 0;
    std::visit(Overloaded{[&](const fault::Delay& d) {
                            if (d.delay_s.Min() < 0) Fail(origin, key + ".delay_s", "expected a delay >= 0 s");
                          },
                          [&](const fault::Intermittent& m) {
                            if (!(m.period_s.Min() > 0)) Fail(origin, key + ".period_s", "expected a period > 0 s");
                            if (m.duty.Min() < 0 || m.duty.Max() > 1) Fail(origin, key + ".duty", "expected a duty in [0, 1]");
                          },
                          [&](const fault::Noise& n) {
                            for (const auto& d : n.std.components)
                              if (d.Min() < 0) Fail(origin, key + ".std", "expected std >= 0");
                            CheckVector(n.std, origin, key + ".std", dim);
                          },
                          [&](const fault::Bias& b) { CheckVector(b.offset, origin, key + ".offset", dim); },
                          [&](const fault::Scale& m) { CheckVector(m.factor, origin, key + ".factor", dim); },
                          [](const auto&) {}},
               f.params);
    if (engine) continue;
    // A plant channel: the window is all the Plant interface carries.
    if (t.HasGaitCondition())
      Fail(origin, key + ".trigger",
           "plant channel '" + f.channel + "' takes a time window (at_s/from_s, until_s); gait-state "
           "conditions (step, support, phase) apply to pushes and to the engine's feedback.*/command.* channels");
    ChannelFault cf = DrawChannelFault(c, i, 0, 1);
    cf.t_start_s = cf.t_end_s = std::numeric_limits<double>::infinity();
    try {
      probe.AddChannelFault(cf);
    } catch (const InputError& e) {
      Fail(origin, key + ".type", e.what());
    }
  }
}

ChannelFault ChannelFaultFor(const Campaign& c, std::size_t i, std::vector<double> value) {
  const FaultSpec& f = c.faults[i];
  ChannelFault cf;
  cf.channel = f.channel;
  // The plants know dropout as off.
  const auto* off = std::get_if<fault::Off>(&f.params);
  cf.type = off ? "off" : f.TypeName();
  cf.t_start_s = f.trigger.Start();
  cf.t_end_s = f.trigger.until_s;
  cf.value = std::move(value);
  return cf;
}

ChannelFault DrawChannelFault(const Campaign& c, std::size_t i, std::int64_t index, std::size_t dimension) {
  return ChannelFaultFor(c, i, SampledFaults(c, index).ChannelValues(i, dimension));
}

nlohmann::json FaultCoverage(const Campaign& c, const ResultStore& store) {
  const std::vector<FaultTally> tallies = store.FaultTallies();
  nlohmann::json faults = nlohmann::json::array();
  nlohmann::json ineffective = nlohmann::json::array();
  for (std::size_t i = 0; i < c.faults.size(); ++i) {
    FaultTally t;
    t.fault = static_cast<std::int64_t>(i);
    for (const auto& x : tallies)
      if (x.fault == t.fault) t = x;
    const std::string key = "faults[" + std::to_string(i) + "]: " + c.faults[i].channel + " " + c.faults[i].TypeName();
    faults.push_back({{"fault", i},
                      {"key", key},
                      {"episodes_present", t.present},
                      {"episodes_effective", t.effective},
                      {"max_abs_effect", std::isfinite(t.max_abs_effect) ? nlohmann::json(t.max_abs_effect) : nlohmann::json(nullptr)}});
    if (t.effective == 0) ineffective.push_back(key);
  }
  return {{"episodes", store.Count()}, {"faults", faults}, {"ineffective", ineffective}};
}

nlohmann::json RecordFaultCoverage(const Campaign& c, ResultStore& store) {
  nlohmann::json cov = FaultCoverage(c, store);
  store.SetInfo("fault_coverage", cov);
  return cov;
}

}  // namespace gaitproof
