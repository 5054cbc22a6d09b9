// The public API's session (include/gaitproof/gaitproof.h) over the engine's scenario session
// (engine/session.h): each API type converted from and to the engine's own (api/convert.h),
// and the engine's errors rethrown as the API's.
#include "gaitproof/gaitproof.h"

#include <filesystem>
#include <set>
#include <utility>

#include "api/convert.h"
#include "core/error.h"
#include "engine/campaign.h"
#include "engine/provenance.h"
#include "engine/session.h"
#include "store/store.h"

namespace gaitproof::api {

using namespace detail;

namespace {

PushOccurrence Push(PushTiming timing, Vec3 force_N, double duration_s, PushProfile profile) {
  PushOccurrence p;
  p.force_N = force_N;
  p.duration_s = duration_s;
  p.profile = profile;
  p.timing = timing;
  return p;
}

}  // namespace

PushOccurrence PushOccurrence::AtTrigger(Vec3 force_N, double duration_s, PushProfile profile) {
  return Push(PushTiming::kAtTrigger, force_N, duration_s, profile);
}

PushOccurrence PushOccurrence::AtPhase(double phase, Vec3 force_N, double duration_s, PushProfile profile) {
  PushOccurrence p = Push(PushTiming::kAtPhase, force_N, duration_s, profile);
  p.phase = phase;
  return p;
}

PushOccurrence PushOccurrence::AtTime(double t_s, Vec3 force_N, double duration_s, PushProfile profile) {
  PushOccurrence p = Push(PushTiming::kAtTime, force_N, duration_s, profile);
  p.t_s = t_s;
  return p;
}

PushOccurrence PushOccurrence::AtStepPhase(std::int64_t step, double phase, Vec3 force_N, double duration_s,
                                           PushProfile profile) {
  PushOccurrence p = Push(PushTiming::kAtStepPhase, force_N, duration_s, profile);
  p.step = step;
  p.phase = phase;
  return p;
}

const Verdict* EpisodeOutcome::Find(const std::string& id) const {
  for (const Verdict& v : verdicts)
    if (v.requirement_id == id) return &v;
  return nullptr;
}

struct Session::Impl {
  eng::ScenarioSession session;
  /// The sampled-run database RunSampled(indices, db_path) writes to, kept open between calls.
  std::string sampled_path;
  std::unique_ptr<eng::ResultStore> sampled_store;
};

namespace {

/// Opens the sampled-run database of campaign `c` at `path`, creating it when absent.
std::unique_ptr<eng::ResultStore> OpenSampledStore(const eng::Campaign& c, const std::string& path) {
  if (!std::filesystem::exists(path)) {
    eng::Manifest m;
    m.campaign_name = c.name;
    m.config = eng::ResolvedJson(c);
    m.config_hash = eng::ConfigHash(c);
    m.code_version = eng::CodeVersion();
    m.provenance = eng::BuildProvenance();
    m.episodes = c.episodes;
    m.seed = c.seed;
    m.created_utc = eng::UtcNow();
    return eng::ResultStore::Create(path, m);
  }
  auto store = eng::ResultStore::Open(path, false);
  if (store->Kind() != "sampled")
    throw eng::InputError(path + ": holds chosen episodes (kind '" + store->Kind() +
                          "'), expected a sampled run's database");
  const eng::Manifest m = store->ReadManifest();
  if (m.config_hash != eng::ConfigHash(c))
    throw eng::InputError(path + ": holds campaign '" + m.campaign_name + "' with config hash " + m.config_hash +
                          ", expected campaign '" + c.name + "' with config hash " + eng::ConfigHash(c));
  return store;
}

}  // namespace

Session::Session(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Session::~Session() = default;
Session::Session(Session&&) noexcept = default;
Session& Session::operator=(Session&&) noexcept = default;

Session Session::Load(const std::string& campaign_file, const SessionOptions& options) {
  return Translated([&] {
    eng::ScenarioSessionOptions o;
    o.threads = options.threads;
    o.db_path = options.db_path;
    o.kind = options.label;
    o.resume = options.resume;
    return Session(std::make_unique<Impl>(Impl{eng::ScenarioSession::Load(campaign_file, o), {}, nullptr}));
  });
}

std::string Session::CampaignName() const { return impl_->session.campaign().name; }

std::vector<FaultBox> Session::Box() const {
  return Translated([&] {
    std::vector<FaultBox> out;
    for (const eng::FaultBox& b : impl_->session.Box()) out.push_back(FromEngine(b));
    return out;
  });
}

Scenario Session::EmptyScenario() const {
  return Translated([&] { return FromEngine(impl_->session.EmptyScenario()); });
}

void Session::Validate(const Scenario& scenario) const {
  Translated([&] { impl_->session.Validate(ToEngine(scenario)); });
}

std::vector<EpisodeOutcome> Session::Run(const std::vector<Scenario>& scenarios) {
  return Translated([&] {
    std::vector<eng::Scenario> s;
    s.reserve(scenarios.size());
    for (const Scenario& a : scenarios) s.push_back(ToEngine(a));
    return FromEngine(impl_->session.Run(s));
  });
}

std::vector<EpisodeOutcome> Session::RunSampled(const std::vector<std::int64_t>& indices) {
  return Translated([&] { return FromEngine(impl_->session.RunSampled(indices)); });
}

std::vector<EpisodeOutcome> Session::RunSampled(const std::vector<std::int64_t>& indices, const std::string& db_path) {
  return Translated([&] {
    const eng::Campaign& c = impl_->session.campaign();
    if (impl_->sampled_path != db_path || !impl_->sampled_store) {
      impl_->sampled_store.reset();
      impl_->sampled_store = OpenSampledStore(c, db_path);
      impl_->sampled_path = db_path;
    }
    eng::ResultStore& store = *impl_->sampled_store;
    const std::vector<std::int64_t> have = store.Indices();
    const std::set<std::int64_t> stored(have.begin(), have.end());
    std::set<std::int64_t> asked;
    for (std::int64_t i : indices) {
      if (i < 0 || i >= c.episodes)
        throw eng::InputError(db_path + ": episode index " + std::to_string(i) + " is outside the campaign's [0, " +
                              std::to_string(c.episodes) + ")");
      if (stored.count(i) || !asked.insert(i).second)
        throw eng::InputError(db_path + ": episode " + std::to_string(i) + " is " +
                              (stored.count(i) ? "already stored" : "asked for twice"));
    }
    std::vector<eng::EpisodeResult> results = impl_->session.RunSampled(indices);
    store.Write(results);
    if (static_cast<std::int64_t>(stored.size() + asked.size()) == c.episodes) store.MarkComplete();
    return FromEngine(results);
  });
}

std::int64_t Session::ResumedEpisodes() const { return impl_->session.resumed_episodes(); }

}  // namespace gaitproof::api
