#include "analysis/until_decided.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "engine/runner.h"
#include "store/store.h"

namespace gaitproof {
namespace {

/// Failures of requirement j in row r: a verdict that did not pass, or none at all.
bool Failed(const EpisodeResult& r, const std::string& id) {
  for (const Verdict& v : r.verdicts)
    if (v.requirement_id == id) return !v.passed;
  return true;
}

void CheckOptions(const Campaign& c, const UntilDecidedOptions& o) {
  if (!c.sweep.empty()) throw InputError(c.name + ": certify --until-decided does not run sweeps (certify one point)");
  if (o.look_episodes < 1) throw InputError("--look: expected a positive number of episodes between looks");
  if (o.max_episodes < o.look_episodes)
    throw InputError("--max-episodes: expected at least --look (" + std::to_string(o.look_episodes) + ") episodes");
  if (o.run.out_dir.empty()) throw InputError("--out: expected the output folder");
  for (const Requirement& r : c.requirements.set.requirements)
    if (!(r.max_failure_probability > 0.0 && r.max_failure_probability < 1.0))
      throw InputError(c.name + ": requirement '" + r.id +
                       "': certify --until-decided needs a max_failure_probability in (0, 1)");
}

}  // namespace

UntilDecidedResult RunUntilDecided(const Campaign& campaign, const UntilDecidedOptions& options) {
  CheckOptions(campaign, options);
  Campaign c = campaign;
  c.episodes = options.max_episodes;  // the run plans the maximum; the looks stop it earlier
  const double alpha = 1.0 - c.requirements.set.confidence;
  UntilDecidedResult result;
  result.alpha = alpha;
  std::vector<stats::SequentialDecision> seq;
  for (const Requirement& r : c.requirements.set.requirements) {
    seq.emplace_back(r.max_failure_probability, alpha);
    RequirementDecision d;
    d.id = r.id;
    d.allowed = r.max_failure_probability;
    d.prior_a = seq.back().sequence().prior_a();
    d.prior_b = seq.back().sequence().prior_b();
    result.requirements.push_back(d);
  }
  std::filesystem::create_directories(options.run.out_dir);
  const std::string db = (std::filesystem::path(options.run.out_dir) / "results.db").string();
  bool resume = options.run.resume;
  std::int64_t n = 0;
  while (n < options.max_episodes) {
    const std::int64_t next = std::min(options.max_episodes, n + options.look_episodes);
    RunOptions ro;
    ro.db_path = db;
    ro.threads = options.run.threads;
    ro.progress = false;
    ro.resume = resume || n > 0;
    ro.stop = options.run.stop;
    ro.index_limit = next;
    // Under an executor (the ranks of an MPI job) a look's episodes go out in batches that give
    // every rank's threads work; the rows do not depend on the batching.
    ro.executor = options.run.executor;
    if (ro.executor) ro.batch_size = static_cast<std::size_t>(std::max<std::int64_t>(1, options.executor_batch));
    const RunSummary s = RunCampaign(c, ro);
    if (s.interrupted || (options.run.stop && options.run.stop->load())) {
      result.interrupted = true;
      break;
    }
    const auto store = ResultStore::Open(db, true);
    for (std::int64_t i = n; i < next; ++i) {
      const EpisodeResult row = store->Read(i);
      for (std::size_t j = 0; j < seq.size(); ++j)
        if (Failed(row, result.requirements[j].id)) ++result.requirements[j].k;
    }
    n = next;
    result.looks.push_back(n);
    bool all_decided = true;
    for (std::size_t j = 0; j < seq.size(); ++j) {
      RequirementDecision& d = result.requirements[j];
      d.n = n;
      d.decision = seq[j].Look(d.k, n);
      d.decided_at = seq[j].decided_at_n();
      d.interval = seq[j].interval();
      all_decided = all_decided && d.decision != stats::Decision::kInconclusive;
    }
    if (options.run.progress) {
      std::int64_t open = 0;
      for (const RequirementDecision& d : result.requirements) open += d.decision == stats::Decision::kInconclusive;
      std::fprintf(stderr, "look %zu at %lld episodes: %lld of %zu requirements undecided\n", result.looks.size(),
                   static_cast<long long>(n), static_cast<long long>(open), result.requirements.size());
    }
    if (all_decided) break;
  }
  result.episodes = n;
  bool all_meet = !result.requirements.empty();
  result.decision = stats::Decision::kInconclusive;
  for (const RequirementDecision& d : result.requirements) {
    if (d.decision == stats::Decision::kFails) result.decision = stats::Decision::kFails;
    all_meet = all_meet && d.decision == stats::Decision::kMeets;
  }
  if (result.decision != stats::Decision::kFails && all_meet) result.decision = stats::Decision::kMeets;
  return result;
}

nlohmann::json CertificateJson(const Campaign& c, const UntilDecidedOptions& options, const UntilDecidedResult& r) {
  nlohmann::json j;
  j["format"] = "gaitproof-certificate-1";
  j["campaign"] = c.name;
  j["database"] = (std::filesystem::path(options.run.out_dir) / "results.db").string();
  j["stopping_rule"] = {
      {"method", "Robbins' beta-binomial mixture confidence sequence (anytime-valid), running intersection"},
      {"reference", "docs/monitors.md §5.4"},
      {"alpha", r.alpha},
      {"look_every_episodes", options.look_episodes},
      {"max_episodes", options.max_episodes},
      {"episodes", "the sampled indices 0..n-1 of the campaign"}};
  j["looks"] = r.looks;
  j["episodes"] = r.episodes;
  j["interrupted"] = r.interrupted;
  j["decision"] = stats::DecisionName(r.decision);
  nlohmann::json reqs = nlohmann::json::array();
  for (const RequirementDecision& d : r.requirements)
    reqs.push_back({{"id", d.id},
                    {"max_failure_probability", d.allowed},
                    {"k", d.k},
                    {"n", d.n},
                    {"decision", stats::DecisionName(d.decision)},
                    {"decided_at_episodes", d.decided_at >= 0 ? nlohmann::json(d.decided_at) : nlohmann::json(nullptr)},
                    {"interval", {{"lo", d.interval.lo}, {"hi", d.interval.hi}}},
                    {"prior", {{"a", d.prior_a}, {"b", d.prior_b}}}});
  j["requirements"] = std::move(reqs);
  return j;
}

std::string CertificateTable(const Campaign& c, const UntilDecidedResult& r) {
  std::ostringstream os;
  os << "certify --until-decided '" << c.name << "': " << r.episodes << " episodes in " << r.looks.size()
     << " looks" << (r.interrupted ? " (interrupted)" : "") << "\n";
  os << "stopping rule: anytime-valid beta-binomial mixture confidence sequence at alpha " << r.alpha
     << " (docs/monitors.md §5.4)\n\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-12s %-14s %-8s %-26s %-13s %s\n", "requirement", "k / n", "allowed",
                "confidence sequence", "verdict", "decided at");
  os << line;
  for (const RequirementDecision& d : r.requirements) {
    const std::string kn = std::to_string(d.k) + " / " + std::to_string(d.n);
    char cs[64];
    std::snprintf(cs, sizeof cs, "[%.3g, %.3g]", d.interval.lo, d.interval.hi);
    const std::string at = d.decided_at >= 0 ? std::to_string(d.decided_at) + " episodes" : std::string("-");
    std::snprintf(line, sizeof line, "%-12s %-14s %-8.3g %-26s %-13s %s\n", d.id.c_str(), kn.c_str(), d.allowed, cs,
                  d.decision == stats::Decision::kFails ? "FAILS" : stats::DecisionName(d.decision), at.c_str());
    os << line;
  }
  os << "\n";
  switch (r.decision) {
    case stats::Decision::kMeets: os << "CERTIFIED: every requirement meets its bound.\n"; break;
    case stats::Decision::kFails: os << "NOT CERTIFIED: a requirement is shown to exceed its bound.\n"; break;
    case stats::Decision::kInconclusive:
      os << "NOT YET DECIDED after " << r.episodes << " episodes (raise --max-episodes to go on).\n";
      break;
  }
  return os.str();
}

int UntilDecidedExitCode(const UntilDecidedResult& r) {
  switch (r.decision) {
    case stats::Decision::kMeets: return 0;
    case stats::Decision::kFails: return 1;
    case stats::Decision::kInconclusive: break;
  }
  return 4;
}

}  // namespace gaitproof
