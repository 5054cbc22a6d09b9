#include "analysis/estimate.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <openturns/ComposedDistribution.hxx>
#include <openturns/Normal.hxx>
#include <openturns/TruncatedDistribution.hxx>
#include <openturns/TruncatedNormal.hxx>
#include <openturns/Uniform.hxx>

#include "core/files.h"
#include "store/store.h"

namespace gaitproof {

namespace {

[[noreturn]] void Bad(const std::string& option, const std::string& what) {
  throw InputError("estimate: " + option + ": " + what);
}

/// The campaign's marginal of one dimension as an OpenTURNS distribution.
OT::Distribution Marginal(const SearchDimension& d) {
  const ParameterRange& r = d.r;
  if (r.distribution == "uniform") return OT::Uniform(r.lo, r.hi);
  if (r.distribution == "normal") {
    const OT::Normal N(r.mean, r.std);
    const bool flo = std::isfinite(r.lo), fhi = std::isfinite(r.hi);
    if (flo && fhi) return OT::TruncatedNormal(r.mean, r.std, r.lo, r.hi);
    if (flo) return OT::TruncatedDistribution(N, r.lo, OT::TruncatedDistribution::LOWER);
    if (fhi) return OT::TruncatedDistribution(N, r.hi, OT::TruncatedDistribution::UPPER);
    return N;
  }
  throw InputError("estimate: campaign: " + r.key + ": a '" + r.distribution +
                   "' distribution is not estimated over (uniform and normal ones are)");
}

}  // namespace

double RequirementRobustness(const EpisodeResult& r, const std::string& id) {
  const Verdict* v = FindVerdict(r, id);
  if (!v) return std::numeric_limits<double>::quiet_NaN();  // no verdict: counted as failed
  double rob = std::isfinite(v->worst_margin) ? v->worst_margin / v->char_scale : (v->passed ? 1e300 : -1e300);
  if (!v->passed) rob = std::min(rob, -1e-12);
  if (v->passed) rob = std::max(rob, 0.0);
  return rob;
}

double UnionRobustness(double a, double b) {
  // std::min would drop a NaN (a missing verdict) and so count the episode as passing it.
  if (std::isnan(a) || std::isnan(b)) return std::numeric_limits<double>::quiet_NaN();
  return std::min(a, b);
}

void CheckRequirementOrAny(const Campaign& c, const std::string& requirement, const std::string& command) {
  bool known = requirement == "any";
  std::string ids;
  for (const Requirement& r : c.requirements.set.requirements) {
    known = known || r.id == requirement;
    ids += (ids.empty() ? "" : ", ") + r.id;
  }
  if (!known)
    throw InputError(command + ": --requirement: campaign '" + c.name + "' has no requirement '" + requirement +
                     "' (it has: " + ids + "; or 'any' for the failure of any of them)");
}

void CheckEstimateOptions(const Campaign& c, const EstimateOptions& o) {
  CheckRequirementOrAny(c, o.requirement, "estimate");
  CheckRareEventSettings(o.settings);
  for (std::size_t i = 0; i < c.faults.size(); ++i) {
    const FaultSpec& f = c.faults[i];
    if (f.probability > 0.0 && f.probability < 1.0)
      throw InputError("estimate: campaign '" + c.name + "': faults[" + std::to_string(i) + "] (" + f.channel + " " + f.TypeName() +
                       ") is present with probability " + std::to_string(f.probability) +
                       ": a fault's presence is discrete and is not estimated over (give it probability 1 or 0)");
  }
  for (const FaultBox& b : SearchBox(c))
    for (const ParameterRange& r : b.ranges) {
      if (r.Fixed()) continue;
      if (r.distribution == "choice")
        throw InputError("estimate: campaign '" + c.name + "': " + r.key +
                         ": a choice distribution is discrete and is not estimated over (uniform and normal ones are)");
      if (r.broadcast)
        throw InputError("estimate: campaign '" + c.name + "': " + r.key +
                         ": one draw shared by every component is not estimated over (give one distribution per component)");
    }
  std::vector<std::int64_t> one(c.faults.size(), 1);
  SearchDimensions(c, one, false, true, "estimate");
}

EstimateResult RunEstimate(const Campaign& c, const EstimateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CheckEstimateOptions(c, options);
  if (options.run.out_dir.empty()) Bad("--out", "expected an output folder");
  EstimateResult res;
  res.db_path = (std::filesystem::path(options.run.out_dir) / "results.db").string();
  res.json_path = (std::filesystem::path(options.run.out_dir) / "estimate.json").string();
  if (!options.run.resume && std::filesystem::exists(res.db_path))
    throw InputError(res.db_path + ": results database already exists; give a new --out folder, or continue it with --resume");

  const std::vector<std::int64_t> occurrences = PushOccurrencesUnpushed(c);
  res.dims = SearchDimensions(c, occurrences, false, true, "estimate");
  const std::size_t n = res.dims.size();
  if (options.settings.method == "nais" && n > 10)
    Bad("--method", "nais: campaign '" + c.name + "' has " + std::to_string(n) +
                        " random dimensions; OpenTURNS 1.20's NAIS is unreliable beyond about 10 (measured on "
                        "paper_lipm_7.9N.yaml, 30 dimensions: 10 estimates from 2.9e-6 to 1.1e-2 around 2.5e-3, 2 of "
                        "10 intervals covering it): use --method subset");
  OT::Collection<OT::Distribution> marginals;
  for (const SearchDimension& d : res.dims) marginals.add(Marginal(d));
  const OT::ComposedDistribution joint(marginals);
  const OT::Function to_physical = joint.getInverseIsoProbabilisticTransformation();

  std::filesystem::create_directories(options.run.out_dir);
  const nlohmann::json info = {{"estimate_options",
                                {{"requirement", options.requirement},
                                 {"method", options.settings.method},
                                 {"budget", options.settings.budget},
                                 {"seed", options.settings.seed},
                                 {"per_level", options.settings.per_level},
                                 {"p0", options.settings.p0}}}};
  ScenarioSession session(c, SessionOptionsFor(options.run, res.db_path, "estimate", info));

  std::vector<std::string> ids;
  if (options.requirement == "any") {
    for (const Requirement& r : c.requirements.set.requirements) ids.push_back(r.id);
  } else {
    ids.push_back(options.requirement);
  }
  const bool tty = isatty(STDERR_FILENO) != 0;
  std::int64_t seq = 0;
  std::vector<Scenario> failure_scenarios;
  const BatchLimitState g = [&](const std::vector<std::vector<double>>& pts) {
    OT::Sample u(static_cast<OT::UnsignedInteger>(pts.size()), static_cast<OT::UnsignedInteger>(n));
    for (std::size_t i = 0; i < pts.size(); ++i)
      for (std::size_t d = 0; d < n; ++d) u(i, d) = pts[i][d];
    const OT::Sample x = to_physical(u);
    std::vector<Scenario> scen;
    std::vector<nlohmann::json> origins;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      std::vector<double> values(n);
      for (std::size_t d = 0; d < n; ++d) values[d] = x(i, d);
      const std::int64_t e = seq + static_cast<std::int64_t>(i);
      // A fresh noise realisation per evaluation, independent of the point (estimate.h).
      scen.push_back(ScenarioWithValues(c, res.dims, occurrences, values, NoiseKey{c.seed, static_cast<std::uint64_t>(e)}));
      origins.push_back({{"kind", "estimate"}, {"method", options.settings.method}, {"seed", options.settings.seed}, {"evaluation", e}});
    }
    const std::vector<EpisodeResult> rs = session.Run(scen, origins);
    std::vector<double> out(rs.size());
    for (std::size_t k = 0; k < rs.size(); ++k) {
      double gmin = std::numeric_limits<double>::infinity();
      for (const std::string& id : ids) gmin = UnionRobustness(gmin, RequirementRobustness(rs[k], id));
      out[k] = gmin;
      if (!(gmin >= 0.0)) {
        res.failure_rows.push_back(rs[k].index);
        if (failure_scenarios.size() < 20) failure_scenarios.push_back(scen[k]);
      }
    }
    seq += static_cast<std::int64_t>(rs.size());
    if (options.run.progress) {
      std::fprintf(stderr, tty ? "\restimate: %lld episodes, %zu in the failure domain   " : "estimate: %lld episodes, %zu in the failure domain\n",
                   static_cast<long long>(seq), res.failure_rows.size());
      std::fflush(stderr);
    }
    return out;
  };
  auto stop = [&] {
    if (StopRequested(options.run, session.store()->Count()))
      res.interrupted = true;
    return res.interrupted;
  };
  res.estimate = EstimateInStandardSpace(n, options.settings, g, stop);
  if (options.run.progress && tty) std::fputc('\n', stderr);
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  res.stored = session.store()->Count();
  res.resumed_episodes = session.resumed_episodes();
  if (res.interrupted) return res;

  nlohmann::json dims = nlohmann::json::array();
  for (const SearchDimension& d : res.dims) {
    nlohmann::json e = {{"key", d.r.key}, {"unit", d.r.unit}, {"distribution", d.r.distribution}};
    if (std::isfinite(d.r.lo)) e["lo"] = d.r.lo;
    if (std::isfinite(d.r.hi)) e["hi"] = d.r.hi;
    if (d.r.distribution == "normal") {
      e["mean"] = d.r.mean;
      e["std"] = d.r.std;
    }
    dims.push_back(std::move(e));
  }
  nlohmann::json fs = nlohmann::json::array();
  for (std::size_t k = 0; k < failure_scenarios.size(); ++k)
    fs.push_back({{"row", res.failure_rows[k]},
                  {"scenario", ScenarioToJson(failure_scenarios[k])},
                  {"replay", "gaitproof replay " + res.db_path + " --episode " + std::to_string(res.failure_rows[k]) +
                                 " --trace failure.csv"}});
  nlohmann::json j = {{"campaign", c.name},
                      {"requirement", options.requirement},
                      {"requirements", ids},
                      {"seed", options.settings.seed},
                      {"budget", options.settings.budget},
                      {"per_level", options.settings.per_level},
                      {"p0", options.settings.p0},
                      {"dimensions", dims},
                      {"push_occurrences", occurrences},
                      {"noise", "each episode draws the plant's own noise with key (campaign seed, evaluation number), "
                                "independently of the point"},
                      {"estimate", res.estimate.ToJson()},
                      {"verdict_of_record", "none: an estimate is evidence, not a certificate; certify bounds the failure "
                                            "probability from plain Monte Carlo (Clopper-Pearson)"},
                      {"failure_rows", res.failure_rows},
                      {"failure_samples", fs},
                      {"wall_time_s", res.wall_time_s}};
  WriteFileAtomically(res.json_path, j.dump(1) + "\n");
  session.mutable_store()->SetInfo("estimate", j);
  session.mutable_store()->MarkComplete();
  return res;
}

}  // namespace gaitproof
