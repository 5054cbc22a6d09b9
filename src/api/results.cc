// The public API's reading of results databases and traces (include/gaitproof/gaitproof.h):
// manifests, episodes, replays and formula robustness, over the store (store/store.h), the
// episode loop (engine/replay.h) and the formula check (engine/formula_check.h).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "api/convert.h"
#include "core/config.h"
#include "core/error.h"
#include "core/monitor.h"
#include "engine/campaign.h"
#include "engine/episode.h"
#include "engine/formula_check.h"
#include "engine/replay.h"
#include "engine/sweep.h"
#include "gaitproof/gaitproof.h"
#include "stl/stl.h"
#include "store/record_codec.h"
#include "store/store.h"

namespace gaitproof::api {

using namespace detail;

Manifest ReadManifest(const std::string& db_path) {
  return Translated([&] {
    auto store = eng::ResultStore::Open(db_path, true);
    const eng::Manifest m = store->ReadManifest();
    Manifest out;
    out.campaign_name = m.campaign_name;
    out.config_hash = m.config_hash;
    out.code_version = m.code_version;
    out.created_utc = m.created_utc;
    out.episodes = m.episodes;
    out.seed = m.seed;
    out.kind = store->Kind();
    out.complete = store->IsComplete();
    out.stored = store->Count();
    out.campaign_json = m.config.dump();
    out.provenance_json = m.provenance.dump();
    return out;
  });
}

std::vector<EpisodeOutcome> ReadEpisodes(const std::string& db_path) {
  return Translated([&] {
    auto store = eng::ResultStore::Open(db_path, true);
    std::vector<EpisodeOutcome> out;
    store->ForEach(
        [&](const eng::EpisodeResult& r) {
          out.push_back(FromEngine(r, db_path + ": episode " + std::to_string(r.index)));
        },
        store->Kind() != "sampled");
    return out;
  });
}

Trace ReadTrace(const std::string& csv_path) {
  return Translated([&] { return FromEngine(eng::Trace::ReadCsv(csv_path)); });
}

Replay ReplayEpisode(const std::string& db_path, std::int64_t episode) {
  return Translated([&] {
    eng::Trace trace;
    eng::EpisodeResult row;
    const eng::EpisodeResult again = eng::ReplayStoredEpisode(db_path, episode, &trace, &row);
    Replay out;
    out.reproduces = eng::Reproduces(row, again);
    const std::string where = db_path + ": episode " + std::to_string(episode);
    out.stored = FromEngine(row, where);
    out.replayed = FromEngine(again, where + " (replayed)");
    out.trace = FromEngine(trace);
    return out;
  });
}

StlResult StlCheck(const Trace& api_trace, const std::string& formula, const std::string& origin) {
  return Translated([&] {
    const eng::FormulaCheck check = eng::CheckFormula(ToEngine(api_trace), formula, {}, origin, "formula '" + formula + "'");
    StlResult out;
    out.formula = formula;
    out.samples = check.samples;
    out.period_s = check.period_s;
    out.time_column = check.time_column;
    out.over_always_body = check.over_always_body;
    out.unit = check.unit;
    const eng::Verdict& v = check.verdict;
    out.robustness = v.worst_margin;
    out.passed = v.passed;
    if (v.n_samples) out.t_worst_s = v.t_worst_s;
    out.first_violation_s = v.first_violation_s;
    out.violation_duration_s = v.violation_duration_s;
    out.undefined_duration_s = v.undefined_duration_s;
    out.series = check.series;
    return out;
  });
}

}  // namespace gaitproof::api
