#include "engine/replay.h"

#include <vector>

#include "core/config.h"
#include "core/error.h"
#include "engine/campaign.h"
#include "engine/episode.h"
#include "engine/sweep.h"
#include "store/record_codec.h"
#include "store/store.h"

namespace gaitproof {

namespace {

/// The campaign of a chosen episode: the stored one, or for a sensitivity design row (a sweep
/// campaign whose row carries origin.axis_values) the stored one at the row's axis values.
Campaign ChosenEpisodeCampaign(const std::string& db_path, const Campaign& c, const EpisodeResult& row) {
  const std::string origin = db_path + ": episode " + std::to_string(row.index);
  if (c.sweep.empty() || !row.origin || !row.origin->fields.contains("axis_values")) return c;
  std::vector<double> values;
  try {
    values = row.origin->fields.at("axis_values").get<std::vector<double>>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(origin + ": origin.axis_values: expected a list of numbers");
  }
  if (values.size() != c.sweep.size())
    throw InputError(origin + ": origin.axis_values: " + std::to_string(values.size()) + " values for " +
                     std::to_string(c.sweep.size()) + " sweep axes");
  return CampaignAt(c, values, db_path + " (manifest)", "episode " + std::to_string(row.index));
}

}  // namespace

EpisodeResult ReplayStoredEpisode(const std::string& db_path, std::int64_t index, Trace* trace, EpisodeResult* stored) {
  auto store = ResultStore::Open(db_path, true);
  const Manifest m = store->ReadManifest();
  const Campaign c = LoadResolvedCampaign(m.config, db_path + " (manifest)");
  // The stored campaign is what hashed to config_hash (a manifest written before a key was
  // renamed loads into today's form, whose hash differs; the stored text is what is checked).
  if (Sha256Hex(CanonicalJson(m.config)) != m.config_hash)
    throw RuntimeFailure(db_path + ": the stored campaign does not hash to its config_hash");
  EpisodeRequest request;
  request.index = index;
  if (store->Kind() == "sampled") {
    const std::int64_t rows = TotalEpisodes(c);
    if (index < 0 || index >= rows)
      throw InputError(db_path + ": --episode " + std::to_string(index) + " is outside [0, " + std::to_string(rows) + ")");
    if (stored) *stored = store->Read(index);
    if (c.sweep.empty()) return EpisodeRunner(c).Run(request, trace);
    // Row p·E + i of a sweep: episode i of point p (engine/sweep.h).
    const std::vector<SweepPoint> points = SweepPoints(c, db_path + " (manifest)");
    const SweepPoint& point = points[static_cast<std::size_t>(index / c.episodes)];
    request.index = index % c.episodes;
    EpisodeResult r = EpisodeRunner(point.campaign).Run(request, trace);
    MarkSweepRow(c, point, request.index, &r);
    return r;
  }
  const EpisodeResult row = store->Read(index);  // InputError naming the index if absent
  const std::string origin = db_path + ": episode " + std::to_string(index);
  if (row.scenario.is_null()) throw InputError(origin + " has no stored scenario to replay");
  request.scenario = ScenarioFromJson(row.scenario, origin);
  request.origin = OriginToJson(row.origin);
  if (stored) *stored = row;
  const Campaign at = ChosenEpisodeCampaign(db_path, c, row);
  ValidateScenario(at, *request.scenario, origin);
  return EpisodeRunner(at).Run(request, trace);
}

bool Reproduces(const EpisodeResult& stored, const EpisodeResult& replayed) {
  return ResultToJson(replayed) == ResultToJson(stored) && (stored.scenario.is_null() || stored.scenario == replayed.scenario);
}

}  // namespace gaitproof
