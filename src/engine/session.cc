#include "engine/session.h"

#include <cmath>
#include <ctime>
#include <filesystem>
#include <utility>

#include "engine/pool.h"
#include "engine/provenance.h"
#include "store/store.h"

namespace gaitproof {

std::unique_ptr<ResultStore> OpenChosenStoreToResume(const Campaign& c, const std::string& db, const std::string& kind,
                                                     const nlohmann::json& info, std::int64_t* stored) {
  std::unique_ptr<ResultStore> store = ResultStore::Open(db, false);
  const Manifest m = store->ReadManifest();
  const std::string hash = ConfigHash(c);
  if (m.config_hash != hash)
    throw InputError(db + ": cannot resume: the database holds config hash " + m.config_hash +
                     ", the campaign and options given now hash to " + hash);
  if (store->Kind() != kind)
    throw InputError(db + ": cannot resume: the database holds " + store->Kind() + " episodes, not " + kind);
  if (info.is_object())
    for (auto it = info.begin(); it != info.end(); ++it) {
      const auto value = store->GetInfo(it.key());
      if (!value || *value != it.value())
        throw InputError(db + ": cannot resume: run_info '" + it.key() + "' is " +
                         (value ? value->dump() : std::string("absent")) + " in the database, " + it.value().dump() +
                         " now (continue it with the options it was started with, or give a new --out)");
    }
  *stored = store->NextIndex();
  if (store->Count() != *stored)
    throw InputError(db + ": cannot resume: rows 0.." + std::to_string(*stored - 1) + " are not all present (" +
                     std::to_string(store->Count()) + " stored)");
  return store;
}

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

ScenarioSession ScenarioSession::Load(const std::string& campaign_file, const ScenarioSessionOptions& options) {
  return ScenarioSession(LoadCampaign(campaign_file), options);
}

bool ScenarioServedFrom(const nlohmann::json& asked, const nlohmann::json& served) {
  if (!asked.is_object() || !served.is_object()) return false;
  if (asked.value("noise", nlohmann::json()) != served.value("noise", nlohmann::json())) return false;
  const nlohmann::json& fa = asked["faults"];
  const nlohmann::json& fs = served["faults"];
  if (!fa.is_array() || !fs.is_array() || fa.size() != fs.size()) return false;
  for (std::size_t i = 0; i < fa.size(); ++i) {
    if (fa[i].value("present", false) != fs[i].value("present", false)) return false;
    if (fa[i].value("value", nlohmann::json()) != fs[i].value("value", nlohmann::json())) return false;
    const nlohmann::json pa = fa[i].value("pushes", nlohmann::json::array());
    const nlohmann::json ps = fs[i].value("pushes", nlohmann::json::array());
    if (ps.size() > pa.size()) return false;
    for (std::size_t k = 0; k < ps.size(); ++k)
      if (pa[k] != ps[k]) return false;
  }
  return true;
}

ScenarioSession::ScenarioSession(Campaign campaign, const ScenarioSessionOptions& options)
    : campaign_(std::make_unique<Campaign>(std::move(campaign))), options_(options) {
  // A session runs one campaign's scenarios; a sweep is a family of campaigns (RunCampaign
  // runs it, or CampaignAt gives one point to a session).
  if (!campaign_->sweep.empty())
    throw InputError(campaign_->name + ": key 'sweep': a session explores one campaign; run a sweep with "
                     "RunCampaign (gaitproof run), or open a session on one point (CampaignAt, engine/sweep.h)");
  if (!options_.db_path.empty()) {
    if (options_.resume && std::filesystem::exists(options_.db_path)) {
      store_ = OpenChosenStoreToResume(*campaign_, options_.db_path, options_.kind, options_.info, &stored_);
    } else {
      store_ = CreateChosenStore(*campaign_, options_.db_path, options_.kind, options_.info);
    }
  }
  pool_ = std::make_unique<EpisodePool>(*campaign_, options_.threads);
}

ScenarioSession::~ScenarioSession() = default;
ScenarioSession::ScenarioSession(ScenarioSession&&) noexcept = default;
ScenarioSession& ScenarioSession::operator=(ScenarioSession&&) noexcept = default;

Scenario ScenarioSession::EmptyScenario() const {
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

void ScenarioSession::Validate(const Scenario& scenario) const { ValidateScenario(*campaign_, scenario, campaign_->name); }

std::vector<EpisodeResult> ScenarioSession::Run(const std::vector<Scenario>& scenarios, const std::vector<nlohmann::json>& origins) {
  if (!origins.empty() && origins.size() != scenarios.size())
    throw InputError("ScenarioSession::Run: " + std::to_string(origins.size()) + " origins for " +
                     std::to_string(scenarios.size()) + " scenarios");
  for (std::size_t i = 0; i < scenarios.size(); ++i)
    ValidateScenario(*campaign_, scenarios[i], campaign_->name + ", scenario " + std::to_string(i));
  const std::int64_t first = store_ ? next_row_ : 0;
  std::vector<EpisodeRequest> requests(scenarios.size());
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    requests[i].index = first + static_cast<std::int64_t>(i);
    requests[i].scenario = scenarios[i];
    requests[i].origin = origins.empty() ? nlohmann::json{{"kind", options_.kind}} : origins[i];
    if (!requests[i].origin.is_object() || !requests[i].origin.contains("kind"))
      requests[i].origin["kind"] = options_.kind;
  }
  if (store_) next_row_ += static_cast<std::int64_t>(requests.size());
  // A resumed database serves its rows; only the requests past them run.
  std::vector<EpisodeResult> results(requests.size());
  std::vector<EpisodeRequest> to_run;
  std::vector<std::size_t> at;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    if (store_ && requests[i].index < stored_) {
      EpisodeResult row = store_->Read(requests[i].index);
      if (OriginToJson(row.origin) != requests[i].origin ||
          !ScenarioServedFrom(ScenarioToJson(*requests[i].scenario), row.scenario))
        throw InputError(store_->path() + ": cannot resume: row " + std::to_string(row.index) +
                         " is not the episode this search asks for next (origin " + OriginToJson(row.origin).dump() + ", asked " +
                         requests[i].origin.dump() + "); give a new --out");
      results[i] = std::move(row);
      ++served_;
    } else {
      to_run.push_back(requests[i]);
      at.push_back(i);
    }
  }
  if (!to_run.empty()) {
    const BatchRunner local = [this](const std::vector<EpisodeRequest>& r) { return pool_->RunBatch(r); };
    std::vector<EpisodeResult> ran = options_.executor ? options_.executor(*campaign_, to_run, local) : local(to_run);
    if (ran.size() != to_run.size())
      throw RuntimeFailure("ScenarioSession::Run: " + std::to_string(ran.size()) + " results for " + std::to_string(to_run.size()) +
                           " requests");
    if (store_) store_->Write(ran);
    for (std::size_t k = 0; k < ran.size(); ++k) results[at[k]] = std::move(ran[k]);
  }
  return results;
}

std::vector<EpisodeResult> ScenarioSession::RunSampled(const std::vector<std::int64_t>& indices) {
  std::vector<EpisodeRequest> requests(indices.size());
  for (std::size_t i = 0; i < indices.size(); ++i) {
    if (indices[i] < 0) throw InputError("ScenarioSession::RunSampled: episode index " + std::to_string(indices[i]) + " < 0");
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
