// The public API's reading of results databases and traces (include/gaitproof/gaitproof.h):
// manifests, episodes, replays and formula robustness, over the store (store/store.h), the
// episode loop (engine/episode.h) and the formula language (stl/stl.h).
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
#include "engine/sweep.h"
#include "gaitproof/gaitproof.h"
#include "stl/stl.h"
#include "store/record_codec.h"
#include "store/store.h"

namespace gaitproof::api {

using namespace detail;

namespace {

std::string Fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

/// The episode's campaign: the sweep point or design row it belongs to, else the stored one.
/// Sets request->index to the episode's index within that campaign.
eng::Campaign ReplayCampaign(const std::string& db_path, const eng::Campaign& c, const eng::EpisodeResult& row,
                             bool sampled, eng::EpisodeRequest* request) {
  const std::string origin = db_path + ": episode " + std::to_string(row.index);
  if (sampled) {
    if (c.sweep.empty()) return c;
    // Row p·E + i of a sweep: episode i of point p (engine/sweep.h).
    const std::vector<eng::SweepPoint> points = eng::SweepPoints(c, db_path + " (manifest)");
    request->index = row.index % c.episodes;
    return points[static_cast<std::size_t>(row.index / c.episodes)].campaign;
  }
  if (row.scenario.is_null()) throw eng::InputError(origin + " has no stored scenario to replay");
  request->scenario = eng::ScenarioFromJson(row.scenario, origin);
  request->origin = eng::OriginToJson(row.origin);
  eng::Campaign at = c;
  if (!c.sweep.empty() && row.origin && row.origin->fields.contains("axis_values")) {
    // A row run at its own values of the sweep's axes (a sensitivity design row).
    std::vector<double> values;
    try {
      values = row.origin->fields.at("axis_values").get<std::vector<double>>();
    } catch (const nlohmann::json::exception&) {
      throw eng::InputError(origin + ": origin.axis_values: expected a list of numbers");
    }
    if (values.size() != c.sweep.size())
      throw eng::InputError(origin + ": origin.axis_values: " + std::to_string(values.size()) + " values for " +
                            std::to_string(c.sweep.size()) + " sweep axes");
    at = eng::CampaignAt(c, values, db_path + " (manifest)", "episode " + std::to_string(row.index));
  }
  eng::ValidateScenario(at, *request->scenario, origin);
  return at;
}

}  // namespace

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
    auto store = eng::ResultStore::Open(db_path, true);
    const eng::Manifest m = store->ReadManifest();
    const eng::Campaign c = eng::LoadResolvedCampaign(m.config, db_path + " (manifest)");
    if (eng::Sha256Hex(eng::CanonicalJson(m.config)) != m.config_hash)
      throw eng::RuntimeFailure(db_path + ": the stored campaign does not hash to its config_hash");
    const bool sampled = store->Kind() == "sampled";
    if (sampled && (episode < 0 || episode >= eng::TotalEpisodes(c)))
      throw eng::InputError(db_path + ": episode " + std::to_string(episode) + " is outside [0, " +
                            std::to_string(eng::TotalEpisodes(c)) + ")");
    const eng::EpisodeResult row = store->Read(episode);  // InputError naming the index if absent
    eng::EpisodeRequest request;
    request.index = episode;
    const eng::Campaign at = ReplayCampaign(db_path, c, row, sampled, &request);
    eng::Trace trace;
    eng::EpisodeRunner runner(at);
    eng::EpisodeResult again = runner.Run(request, &trace);
    if (sampled && !c.sweep.empty()) {
      const std::vector<eng::SweepPoint> points = eng::SweepPoints(c, db_path + " (manifest)");
      eng::MarkSweepRow(c, points[static_cast<std::size_t>(episode / c.episodes)], request.index, &again);
    }
    Replay out;
    out.reproduces = eng::ResultToJson(again) == eng::ResultToJson(row) &&
                     (row.scenario.is_null() || row.scenario == again.scenario);
    const std::string where = db_path + ": episode " + std::to_string(episode);
    out.stored = FromEngine(row, where);
    out.replayed = FromEngine(again, where + " (replayed)");
    out.trace = FromEngine(trace);
    return out;
  });
}

namespace {

/// The trace's time column and its fixed sampling period; InputError naming `origin`.
double SamplingPeriod(const eng::Trace& trace, const std::string& origin, std::string* time_column) {
  time_column->clear();
  for (const char* name : {"time_s", "t"})
    for (const std::string& c : trace.columns)
      if (time_column->empty() && c == name) *time_column = name;
  if (time_column->empty()) throw eng::InputError(origin + ": expected a time column 'time_s' or 't'");
  const std::size_t n = trace.rows.size();
  if (n < 2) throw eng::InputError(origin + ": expected at least 2 samples (the period comes from the time column)");
  const std::vector<double> t = trace.Values(*time_column);
  const double period = (t[n - 1] - t[0]) / static_cast<double>(n - 1);
  if (!(period > 0.0)) throw eng::InputError(origin + ": column '" + *time_column + "': expected increasing times");
  for (std::size_t k = 1; k < n; ++k)
    if (std::abs(t[k] - t[k - 1] - period) > 1e-6 * period)
      throw eng::InputError(origin + ": sample " + std::to_string(k) + ": column '" + *time_column +
                            "': expected samples every " + Fmt(period) + " s, got a step of " + Fmt(t[k] - t[k - 1]) + " s");
  return period;
}

}  // namespace

StlResult StlCheck(const Trace& api_trace, const std::string& formula, const std::string& origin) {
  return Translated([&] {
    const eng::Trace trace = ToEngine(api_trace);
    const std::size_t n = trace.rows.size();
    std::vector<eng::stl::Signal> signals;  // the trace's columns; a known signal keeps its unit
    for (const std::string& c : trace.columns) {
      std::string unit = "?";
      for (const eng::stl::Signal& s : eng::FormulaSignals())
        if (s.name == c) unit = s.unit;
      signals.push_back({c, unit});
    }
    StlResult out;
    out.formula = formula;
    out.samples = n;
    out.period_s = SamplingPeriod(trace, origin, &out.time_column);
    eng::stl::Formula f;
    try {
      f = eng::stl::Parse(formula, signals, {});
      eng::stl::Discretise(f, out.period_s);
    } catch (const eng::InputError& e) {
      throw eng::InputError("formula '" + formula + "': " + e.what());
    }
    std::vector<std::vector<double>> columns(trace.columns.size());
    std::vector<const double*> ptrs(trace.columns.size(), nullptr);
    for (int s : f.signals_used) {
      columns[static_cast<std::size_t>(s)] = trace.Values(trace.columns[static_cast<std::size_t>(s)]);
      ptrs[static_cast<std::size_t>(s)] = columns[static_cast<std::size_t>(s)].data();
    }
    const auto rho = eng::stl::EvaluateOffline(f, ptrs, n);
    const std::vector<double> t = trace.Values(out.time_column);
    eng::MarginTracker tracker;
    const int body = f.VerdictBody();
    out.over_always_body = body >= 0;
    const std::vector<double>& series = rho[static_cast<std::size_t>(body >= 0 ? body : f.root)];
    if (body >= 0) {
      for (std::size_t k = 0; k < n; ++k) tracker.Observe(t[k], series[k], out.period_s);
    } else {
      tracker.Observe(t[0], series[0], out.period_s);
    }
    eng::Verdict v;
    tracker.FillVerdict(&v);
    out.unit = eng::stl::UnitOf(f, signals);
    out.robustness = v.worst_margin;
    out.passed = v.passed;
    if (v.n_samples) out.t_worst_s = v.t_worst_s;
    out.first_violation_s = v.first_violation_s;
    out.violation_duration_s = v.violation_duration_s;
    out.undefined_duration_s = v.undefined_duration_s;
    out.series.assign(series.begin(), series.begin() + static_cast<std::ptrdiff_t>(n));
    return out;
  });
}

}  // namespace gaitproof::api
