#include "gaitproof/gaitproof.h"

#include <ctime>
#include <utility>

#include "engine/pool.h"
#include "engine/provenance.h"
#include "store/store.h"

namespace gaitproof {

std::unique_ptr<ResultStore> CreateChosenStore(const Campaign& c, const std::string& path, const std::string& kind,
                                               const nlohmann::json& info) {
  if (kind.empty() || kind == "sampled")
    throw InputError("a database of chosen episodes needs a kind other than 'sampled', got '" + kind + "'");
  Manifest m;
  m.campaign_name = c.name;
  m.config = ResolvedJson(c);
  m.config_hash = ConfigHash(c);
  m.code_version = CodeVersion();
  m.provenance = BuildProvenance();
  m.episodes = c.episodes;
  m.seed = c.seed;
  m.created_utc = UtcNow();
  nlohmann::json all = info.is_object() ? info : nlohmann::json::object();
  all["kind"] = kind;
  return ResultStore::Create(path, m, all);
}

Session Session::Load(const std::string& campaign_file, const SessionOptions& options) {
  return Session(LoadCampaign(campaign_file), options);
}

Session::Session(Campaign campaign, const SessionOptions& options)
    : campaign_(std::make_unique<Campaign>(std::move(campaign))), options_(options) {
  if (!options_.db_path.empty()) store_ = CreateChosenStore(*campaign_, options_.db_path, options_.kind);
  pool_ = std::make_unique<EpisodePool>(*campaign_, options_.threads);
}

Session::~Session() = default;
Session::Session(Session&&) noexcept = default;
Session& Session::operator=(Session&&) noexcept = default;

Scenario Session::EmptyScenario() const {
  Scenario s;
  s.noise = {campaign_->seed, 0};
  const std::vector<FaultBox> box = Box();
  for (std::size_t i = 0; i < campaign_->faults.size(); ++i) {
    FaultDraw d;
    d.present = campaign_->faults[i].probability > 0.0;
    if (d.present && !box[i].push)
      for (const ParameterRange& r : box[i].ranges)
        d.value.push_back(!r.choices.empty() ? r.choices.front()
                          : std::isfinite(r.lo) && std::isfinite(r.hi) ? 0.5 * (r.lo + r.hi)
                          : std::isfinite(r.lo) ? r.lo : std::isfinite(r.hi) ? r.hi : 0.0);
    s.faults.push_back(std::move(d));
  }
  return s;
}

void Session::Validate(const Scenario& scenario) const { ValidateScenario(*campaign_, scenario, campaign_->name); }

std::vector<EpisodeResult> Session::Run(const std::vector<Scenario>& scenarios, const std::vector<nlohmann::json>& origins) {
  if (!origins.empty() && origins.size() != scenarios.size())
    throw InputError("Session::Run: " + std::to_string(origins.size()) + " origins for " +
                     std::to_string(scenarios.size()) + " scenarios");
  for (std::size_t i = 0; i < scenarios.size(); ++i)
    ValidateScenario(*campaign_, scenarios[i], campaign_->name + ", scenario " + std::to_string(i));
  const std::int64_t first = store_ ? store_->NextIndex() : 0;
  std::vector<EpisodeRequest> requests(scenarios.size());
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    requests[i].index = first + static_cast<std::int64_t>(i);
    requests[i].scenario = scenarios[i];
    requests[i].origin = origins.empty() ? nlohmann::json{{"kind", options_.kind}} : origins[i];
    if (!requests[i].origin.is_object() || !requests[i].origin.contains("kind"))
      requests[i].origin["kind"] = options_.kind;
  }
  std::vector<EpisodeResult> results = pool_->RunBatch(requests);
  if (store_) store_->Write(results);
  return results;
}

std::vector<EpisodeResult> Session::RunSampled(const std::vector<std::int64_t>& indices) {
  std::vector<EpisodeRequest> requests(indices.size());
  for (std::size_t i = 0; i < indices.size(); ++i) {
    if (indices[i] < 0) throw InputError("Session::RunSampled: episode index " + std::to_string(indices[i]) + " < 0");
    requests[i].index = indices[i];
  }
  return pool_->RunBatch(requests);
}

const Verdict* FindVerdict(const EpisodeResult& r, const std::string& id) {
  for (const Verdict& v : r.verdicts)
    if (v.requirement_id == id) return &v;
  return nullptr;
}

}  // namespace gaitproof
