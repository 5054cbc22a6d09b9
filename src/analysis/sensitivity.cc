#include "analysis/sensitivity.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>

#include <openturns/ComposedDistribution.hxx>
#include <openturns/JansenSensitivityAlgorithm.hxx>
#include <openturns/Log.hxx>
#include <openturns/MartinezSensitivityAlgorithm.hxx>
#include <openturns/MauntzKucherenkoSensitivityAlgorithm.hxx>
#include <openturns/RandomGenerator.hxx>
#include <openturns/SaltelliSensitivityAlgorithm.hxx>
#include <openturns/SobolIndicesAlgorithm.hxx>
#include <openturns/SobolIndicesExperiment.hxx>
#include <openturns/Uniform.hxx>

#include "analysis/estimate.h"  // RequirementRobustness
#include "core/error.h"
#include "core/files.h"
#include "engine/episode.h"
#include "engine/sweep.h"
#include "engine/session.h"
#include "store/store.h"

namespace gaitproof {

const char* const kEpisodeDrawsInput = "episode draws";

namespace {

[[noreturn]] void Bad(const std::string& option, const std::string& what) {
  throw InputError("sensitivity: " + option + ": " + what);
}

/// The episode index of the design's last coordinate: floor(u·2^31), in [0, 2^31).
constexpr double kIndexSpan = 2147483648.0;
std::int64_t EpisodeIndex(double u) {
  const double v = std::floor(u * kIndexSpan);
  return static_cast<std::int64_t>(std::clamp(v, 0.0, kIndexSpan - 1.0));
}

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

nlohmann::json Fin(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

/// The axis ranges [min(values), max(values)].
std::vector<std::pair<double, double>> Ranges(const Campaign& c) {
  std::vector<std::pair<double, double>> r;
  for (const SweepAxis& a : c.sweep) {
    const auto [lo, hi] = std::minmax_element(a.values.begin(), a.values.end());
    r.emplace_back(*lo, *hi);
  }
  return r;
}

}  // namespace

void CheckSobolSettings(const SobolSettings& s) {
  if (s.estimator != "saltelli" && s.estimator != "jansen" && s.estimator != "martinez" && s.estimator != "mauntz")
    Bad("--estimator", "expected saltelli, jansen, martinez or mauntz, got '" + s.estimator + "'");
  if (s.size < 2) Bad("--size", "expected a base sample size of at least 2, got " + std::to_string(s.size));
  if (s.size > 10000000) Bad("--size", "expected at most 1e7, got " + std::to_string(s.size));
  if (s.bootstrap < 2) Bad("--bootstrap", "expected at least 2 resamples, got " + std::to_string(s.bootstrap));
  if (!(s.confidence > 0.0 && s.confidence < 1.0)) Bad("--confidence", "expected a level in (0, 1)");
}

std::vector<std::vector<double>> SobolDesign(std::size_t n, const SobolSettings& s) {
  CheckSobolSettings(s);
  if (n == 0) Bad("inputs", "nothing to vary");
  OT::Log::Show(OT::Log::NONE);
  OT::RandomGenerator::SetSeed(s.seed);
  const OT::ComposedDistribution unit(OT::Collection<OT::Distribution>(n, OT::Uniform(0.0, 1.0)));
  const OT::SobolIndicesExperiment experiment(unit, static_cast<OT::UnsignedInteger>(s.size), false);
  const OT::Sample x = experiment.generate();
  std::vector<std::vector<double>> out(x.getSize(), std::vector<double>(n));
  for (OT::UnsignedInteger i = 0; i < x.getSize(); ++i)
    for (std::size_t d = 0; d < n; ++d) out[i][d] = x(i, d);
  return out;
}

std::string SobolIntervalDefinition(const SobolSettings& s) {
  return "OpenTURNS bootstrap: " + std::to_string(s.bootstrap) +
         " resamples (with replacement) of the N base rows, each carrying its rows of every pick-freeze block; each "
         "index's interval is the [" + Number((1.0 - s.confidence) / 2.0) + ", " + Number((1.0 + s.confidence) / 2.0) +
         "] quantiles of a kernel-smoothed fit of its bootstrap sample (pointwise, one index at a time: not "
         "simultaneous over the inputs)";
}

SobolOutput SobolIndices(const std::vector<std::vector<double>>& design, const std::vector<double>& y,
                         const SobolSettings& s, const std::string& name) {
  CheckSobolSettings(s);
  const std::size_t n = design.empty() ? 0 : design[0].size();
  const auto N = static_cast<std::size_t>(s.size);
  GP_CHECK(design.size() == (n + 2) * N && y.size() == design.size(), "SobolIndices: " << y.size() << " outputs for " << (n + 2) * N << " design rows");
  SobolOutput out;
  out.name = name;
  out.inputs.assign(n, SobolIndex{});
  double sum = 0.0;
  for (double v : y) {
    if (!std::isfinite(v)) {
      out.note = "the output is not finite in some episode (a verdict without a finite margin): no indices";
      return out;
    }
    sum += v;
  }
  out.mean = sum / static_cast<double>(y.size());
  double ss = 0.0;
  for (double v : y) ss += (v - out.mean) * (v - out.mean);
  out.variance = ss / static_cast<double>(y.size() - 1);
  // The estimators divide by the variance of the first block (A) and of the pooled blocks.
  double a_lo = y[0], a_hi = y[0];
  for (std::size_t i = 0; i < N; ++i) a_lo = std::min(a_lo, y[i]), a_hi = std::max(a_hi, y[i]);
  if (!(out.variance > 0.0) || a_lo == a_hi) {
    out.note = "the output is constant over the base sample (e.g. no episode failed): the indices are undefined";
    return out;
  }
  OT::Log::Show(OT::Log::NONE);  // its warnings (an index outside [0, 1]) are in the numbers
  OT::Sample X(static_cast<OT::UnsignedInteger>(y.size()), static_cast<OT::UnsignedInteger>(n));
  OT::Sample Y(static_cast<OT::UnsignedInteger>(y.size()), 1);
  for (std::size_t i = 0; i < y.size(); ++i) {
    for (std::size_t d = 0; d < n; ++d) X(static_cast<OT::UnsignedInteger>(i), d) = design[i][d];
    Y(static_cast<OT::UnsignedInteger>(i), 0) = y[i];
  }
  const auto size = static_cast<OT::UnsignedInteger>(N);
  OT::SobolIndicesAlgorithm algo;
  if (s.estimator == "saltelli") {
    algo = OT::SobolIndicesAlgorithm(OT::SaltelliSensitivityAlgorithm(X, Y, size));
  } else if (s.estimator == "jansen") {
    algo = OT::SobolIndicesAlgorithm(OT::JansenSensitivityAlgorithm(X, Y, size));
  } else if (s.estimator == "martinez") {
    algo = OT::SobolIndicesAlgorithm(OT::MartinezSensitivityAlgorithm(X, Y, size));
  } else {
    algo = OT::SobolIndicesAlgorithm(OT::MauntzKucherenkoSensitivityAlgorithm(X, Y, size));
  }
  algo.setUseAsymptoticDistribution(false);
  algo.setBootstrapSize(static_cast<OT::UnsignedInteger>(s.bootstrap));
  algo.setConfidenceLevel(s.confidence);
  // The bootstrap's resampled rows come from OpenTURNS' generator: seeded for the result to
  // repeat (the design drew from the same seed first; this stream is its own).
  OT::RandomGenerator::SetSeed(s.seed + 1);
  const OT::Point first = algo.getFirstOrderIndices(0);
  const OT::Point total = algo.getTotalOrderIndices(0);
  for (std::size_t d = 0; d < n; ++d) {
    out.inputs[d].first = first[d];
    out.inputs[d].total = total[d];
  }
  try {
    const OT::Interval fi = algo.getFirstOrderIndicesInterval();
    const OT::Interval ti = algo.getTotalOrderIndicesInterval();
    for (std::size_t d = 0; d < n; ++d) {
      out.inputs[d].first_lo = fi.getLowerBound()[d];
      out.inputs[d].first_hi = fi.getUpperBound()[d];
      out.inputs[d].total_lo = ti.getLowerBound()[d];
      out.inputs[d].total_hi = ti.getUpperBound()[d];
    }
  } catch (const OT::Exception& e) {
    // A resample whose output is constant (a rare failure indicator) has no indices.
    out.note = std::string("no bootstrap interval: ") + e.what();
  }
  out.defined = true;
  return out;
}

nlohmann::json SobolOutput::ToJson(const std::vector<std::string>& input_names) const {
  nlohmann::json j = {{"output", name}, {"defined", defined}, {"mean", Fin(mean)}, {"variance", Fin(variance)}};
  if (!note.empty()) j["note"] = note;
  nlohmann::json ins = nlohmann::json::array();
  for (std::size_t d = 0; d < inputs.size(); ++d) {
    const SobolIndex& x = inputs[d];
    ins.push_back({{"input", d < input_names.size() ? input_names[d] : std::to_string(d)},
                   {"first_order", {{"index", Fin(x.first)}, {"lo", Fin(x.first_lo)}, {"hi", Fin(x.first_hi)}}},
                   {"total", {{"index", Fin(x.total)}, {"lo", Fin(x.total_lo)}, {"hi", Fin(x.total_hi)}}}});
  }
  j["indices"] = ins;
  return j;
}

void CheckSensitivityOptions(const Campaign& c, const SensitivityOptions& o) {
  if (c.sweep.empty())
    throw InputError("sensitivity: campaign '" + c.name +
                     "': key 'sweep': expected at least one sweep axis (the parameters whose influence is measured, "
                     "each read as the uniform range [min(values), max(values)])");
  const auto ranges = Ranges(c);
  for (std::size_t k = 0; k < ranges.size(); ++k)
    if (!(ranges[k].first < ranges[k].second))
      throw InputError("sensitivity: campaign '" + c.name + "': key 'sweep[" + std::to_string(k) +
                       "].values': expected at least 2 distinct values (the axis's range is [min, max])");
  CheckRequirementOrAny(c, o.requirement, "sensitivity");
  CheckSobolSettings(o.settings);
  if (o.run.threads < 0) Bad("--threads", "expected 0 (all cores) or more");
  if (o.run.executor)
    Bad("executor", "a sensitivity study runs its design rows at their own points of the sweep axes in this process: "
                    "it takes no batch executor");
  // Every corner of the box (at most 2^12 of them checked) and its centre must be a campaign.
  const std::size_t d = ranges.size();
  const std::size_t corners = d <= 12 ? (std::size_t{1} << d) : 0;
  std::vector<double> v(d);
  for (std::size_t m = 0; m <= corners; ++m) {
    for (std::size_t k = 0; k < d; ++k)
      v[k] = m == corners ? 0.5 * (ranges[k].first + ranges[k].second)
                          : (((m >> k) & 1U) ? ranges[k].second : ranges[k].first);
    (void)CampaignAt(c, v, "sensitivity: campaign '" + c.name + "'", m == corners ? "the centre of the ranges" : "a corner of the ranges");
  }
}

namespace {

/// The pick-freeze design of a study and what each of its rows runs.
struct SensitivityDesign {
  const Campaign& c;
  const SobolSettings& s;
  std::vector<std::pair<double, double>> ranges;  // of the sweep axes
  std::vector<std::vector<double>> rows;          // in [0, 1)^(d + 1)
  std::size_t d{0};                               // sweep axes
  std::string origin;

  /// Row k's values of the sweep axes.
  std::vector<double> Values(std::size_t k) const {
    std::vector<double> values(d);
    for (std::size_t a = 0; a < d; ++a) values[a] = ranges[a].first + rows[k][a] * (ranges[a].second - ranges[a].first);
    return values;
  }
  /// Row k's episode index (its own draws).
  std::int64_t Episode(std::size_t k) const { return EpisodeIndex(rows[k][d]); }
  /// Row k's origin in the database.
  nlohmann::json Origin(std::size_t k) const {
    const std::vector<double> values = Values(k);
    return nlohmann::json{{"kind", "sensitivity"},
                          {"row", k},
                          {"episode", Episode(k)},
                          {"axis_values", values},
                          {"values", SweepValuesJson(c, values)},
                          {"estimator", s.estimator},
                          {"size", s.size},
                          {"seed", s.seed}};
  }
  /// Runs row k: its episode in the campaign at its values of the axes.
  EpisodeResult Run(std::size_t k) const {
    const Campaign at = CampaignAt(c, Values(k), origin, "design row " + std::to_string(k));
    EpisodeRunner runner(at);
    EpisodeRequest req;
    req.index = Episode(k);
    EpisodeResult r = runner.Run(req);
    r.index = static_cast<std::int64_t>(k);
    r.origin = OriginFromJson(Origin(k), origin);
    return r;
  }
};

/// Rows [lo, hi) of the design: those below `stored` read back from `store` (each must be the
/// row the design asks for; counted in *served), the others run on `threads` threads.
std::vector<EpisodeResult> DesignRows(const SensitivityDesign& design, std::size_t lo, std::size_t hi,
                                      std::int64_t stored, ResultStore& store, int threads, std::int64_t* served) {
  std::vector<EpisodeResult> out(hi - lo);
  for (std::size_t k = lo; k < hi && static_cast<std::int64_t>(k) < stored; ++k) {
    EpisodeResult row = store.Read(static_cast<std::int64_t>(k));
    const nlohmann::json want = design.Origin(k);
    if (row.origin != OriginFromJson(want, design.origin))
      throw InputError(store.path() + ": cannot resume: row " + std::to_string(k) +
                       " is not the episode the design asks for (origin " + OriginToJson(row.origin).dump() + ", asked " + want.dump() +
                       "); give a new --out");
    out[k - lo] = std::move(row);
    ++*served;
  }
  std::atomic<std::size_t> next{lo};
  std::exception_ptr error;
  std::mutex mu;
  auto work = [&] {
    for (std::size_t k = next.fetch_add(1); k < hi; k = next.fetch_add(1)) {
      if (static_cast<std::int64_t>(k) < stored) continue;  // served above
      try {
        out[k - lo] = design.Run(k);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        next.store(hi);
      }
    }
  };
  std::vector<std::thread> pool;
  const int t = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads), hi - lo));
  for (int i = 1; i < t; ++i) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  return out;
}

/// Whether `r` failed any of `ids` (a missing verdict fails, with no margin) and its worst
/// normalised margin over them.
bool ScoreRow(const EpisodeResult& r, const std::vector<std::string>& ids, double* margin) {
  bool failed = false;
  double m = std::numeric_limits<double>::infinity();
  for (const std::string& id : ids) {
    const double rob = RequirementRobustness(r, id);
    if (std::isnan(rob)) {
      failed = true;  // no verdict: counted as failed, and no margin
      m = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    if (rob < 0.0) failed = true;
    if (!std::isnan(m)) m = std::min(m, rob);
  }
  *margin = m;
  return failed;
}

/// sensitivity.json of a finished study.
nlohmann::json SensitivityJson(const SensitivityDesign& design, const SensitivityOptions& options,
                               const std::vector<std::string>& ids, const SensitivityResult& res) {
  const Campaign& c = design.c;
  const SobolSettings& s = design.s;
  nlohmann::json inputs = nlohmann::json::array();
  for (std::size_t a = 0; a < design.d; ++a)
    inputs.push_back({{"input", c.sweep[a].name},
                      {"paths", c.sweep[a].paths},
                      {"scale", c.sweep[a].scale},
                      {"distribution", "uniform"},
                      {"lo", design.ranges[a].first},
                      {"hi", design.ranges[a].second}});
  inputs.push_back({{"input", kEpisodeDrawsInput},
                    {"distribution", "the episode index floor(u·2^31), u uniform on [0, 1)"},
                    {"what", "the episode's own draws: its pushes (and the plant's noise) from the random streams (campaign "
                             "seed " + std::to_string(c.seed) + ", index)"}});
  nlohmann::json outs = nlohmann::json::array();
  for (const SobolOutput& o : res.outputs) outs.push_back(o.ToJson(res.inputs));
  outs[0]["definition"] = options.requirement == "any"
                              ? "1 when any requirement failed (or gave no verdict), else 0"
                              : "1 when " + options.requirement + " failed (or gave no verdict), else 0";
  outs[1]["definition"] = options.requirement == "any"
                              ? "the minimum over the requirements of the verdict's worst margin over its characteristic "
                                "scale (below 0 when failed): the estimate's union limit state"
                              : "the verdict's worst margin over its characteristic scale (below 0 when failed)";
  return {{"campaign", c.name},
          {"method", "Sobol' indices by pick-freeze (OpenTURNS SobolIndicesExperiment, Monte Carlo base sample)"},
          {"estimator", s.estimator},
          {"size", s.size},
          {"seed", s.seed},
          {"requirement", options.requirement},
          {"requirements", ids},
          {"inputs", inputs},
          {"episodes", res.episodes},
          {"episodes_definition", "N·(d + 2) for d + 1 inputs (d axes and the episode draws): N·(d + 3)"},
          {"failures", res.failures},
          {"interval", {{"confidence", s.confidence}, {"bootstrap", s.bootstrap}, {"definition", SobolIntervalDefinition(s)}}},
          {"outputs", outs},
          {"replay", "gaitproof replay " + res.db_path + " --episode K (K the design row)"},
          {"wall_time_s", res.wall_time_s}};
}

}  // namespace

SensitivityResult RunSensitivity(const Campaign& c, const SensitivityOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CheckSensitivityOptions(c, options);
  if (options.run.out_dir.empty()) Bad("--out", "expected an output folder");
  SensitivityResult res;
  res.db_path = (std::filesystem::path(options.run.out_dir) / "results.db").string();
  res.json_path = (std::filesystem::path(options.run.out_dir) / "sensitivity.json").string();
  if (!options.run.resume && std::filesystem::exists(res.db_path))
    throw InputError(res.db_path + ": results database already exists; give a new --out folder, or continue it with --resume");

  const SobolSettings& s = options.settings;
  SensitivityDesign design{c, s, Ranges(c), {}, c.sweep.size(), "sensitivity: campaign '" + c.name + "'"};
  const std::size_t n = design.d + 1;
  for (const SweepAxis& a : c.sweep) res.inputs.push_back(a.name);
  res.inputs.push_back(kEpisodeDrawsInput);
  design.rows = SobolDesign(n, s);
  const std::size_t rows = design.rows.size();

  std::vector<std::string> ids;
  if (options.requirement == "any") {
    for (const Requirement& r : c.requirements.set.requirements) ids.push_back(r.id);
  } else {
    ids.push_back(options.requirement);
  }

  std::filesystem::create_directories(options.run.out_dir);
  const nlohmann::json run_options = {{"requirement", options.requirement}, {"estimator", s.estimator},
                                      {"size", s.size},                     {"seed", s.seed},
                                      {"bootstrap", s.bootstrap},           {"confidence", s.confidence}};
  const nlohmann::json info = {{"sensitivity_options", run_options}};
  std::int64_t stored = 0;
  auto store = options.run.resume && std::filesystem::exists(res.db_path)
                   ? OpenChosenStoreToResume(c, res.db_path, "sensitivity", info, &stored)
                   : CreateChosenStore(c, res.db_path, "sensitivity", info);
  if (stored > static_cast<std::int64_t>(rows))
    throw InputError(res.db_path + ": cannot resume: it holds " + std::to_string(stored) + " rows, the design has " +
                     std::to_string(rows));

  const int threads = options.run.threads > 0 ? options.run.threads
                                              : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const bool tty = isatty(STDERR_FILENO) != 0;
  std::vector<double> failure(rows, 0.0), margin(rows, 0.0);
  const std::size_t batch = 256;
  for (std::size_t lo = 0; lo < rows; lo += batch) {
    if (StopRequested(options.run, store->Count())) {
      res.interrupted = true;
      break;
    }
    const std::size_t hi = std::min(rows, lo + batch);
    std::vector<EpisodeResult> out = DesignRows(design, lo, hi, stored, *store, threads, &res.resumed_episodes);
    for (std::size_t k = lo; k < hi; ++k) {
      const bool failed = ScoreRow(out[k - lo], ids, &margin[k]);
      failure[k] = failed ? 1.0 : 0.0;
      res.failures += failed ? 1 : 0;
    }
    if (static_cast<std::int64_t>(hi) > stored) {
      // Only the rows past the stored ones are written (a batch the cut split is completed).
      const std::size_t first = static_cast<std::size_t>(std::max<std::int64_t>(stored, static_cast<std::int64_t>(lo)));
      std::vector<EpisodeResult> fresh(std::make_move_iterator(out.begin() + static_cast<std::ptrdiff_t>(first - lo)),
                                       std::make_move_iterator(out.end()));
      store->Write(fresh);
    }
    res.episodes = static_cast<std::int64_t>(hi);
    if (options.run.progress) {
      std::fprintf(stderr, tty ? "\rsensitivity: %lld of %zu episodes, %lld failed   " : "sensitivity: %lld of %zu episodes, %lld failed\n",
                   static_cast<long long>(res.episodes), rows, static_cast<long long>(res.failures));
      std::fflush(stderr);
    }
  }
  if (options.run.progress && tty) std::fputc('\n', stderr);
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (res.interrupted) return res;

  // The indices and their bootstrap are the last phase: a stop requested during it (a signal,
  // or --stop-after-episodes reached by the design's last batch) is honoured between the
  // outputs (every episode is stored; --resume serves them and computes again).
  auto stopped = [&] { return StopRequested(options.run, store->Count()); };
  if (stopped()) {
    res.interrupted = true;
    return res;
  }
  res.outputs.push_back(SobolIndices(design.rows, failure, s, "failure"));
  if (stopped()) {
    res.interrupted = true;
    return res;
  }
  res.outputs.push_back(SobolIndices(design.rows, margin, s, "worst margin"));
  if (stopped()) {
    res.interrupted = true;
    return res;
  }
  res.json = SensitivityJson(design, options, ids, res);
  WriteFileAtomically(res.json_path, res.json.dump(1) + "\n");
  store->SetInfo("sensitivity", res.json);
  store->MarkComplete();
  return res;
}

}  // namespace gaitproof
