#include "report/certify.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/requirements.h"
#include "report/estimate_report.h"
#include "report/sweep_report.h"
#include "report/io.h"
#include "report/summary.h"

namespace gaitproof {

namespace {

/// Left-aligned plain-text columns (ASCII only, so widths are character counts).
std::string Columns(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width;
  for (const auto& r : rows)
    for (std::size_t c = 0; c < r.size(); ++c) {
      if (width.size() <= c) width.push_back(0);
      width[c] = std::max(width[c], r[c].size());
    }
  std::ostringstream os;
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t c = 0; c < r.size(); ++c) {
      line += r[c];
      if (c + 1 < r.size()) line += std::string(width[c] - r[c].size() + 2, ' ');
    }
    os << line << "\n";
  }
  return os.str();
}

std::string NeededText(const RequirementSummary& r) {
  if (!r.target.max_failure_probability) return "-";
  if (!r.still_needed) return "unreachable";
  if (*r.still_needed == 0) return "0";
  return ">= " + std::to_string(*r.still_needed);
}

}  // namespace

RequirementTargets LoadSpecTargets(const std::string& spec_file) {
  const RequirementSet set = LoadRequirementSet(spec_file);
  return TargetsFromSet(set, spec_file);
}

stats::Decision CertificationDecision(const CampaignAnalysis& a) {
  if (a.requirements.empty()) return stats::Decision::kInconclusive;
  bool all_meet = true;
  for (const RequirementSummary& r : a.requirements) {
    if (r.decision == stats::Decision::kFails) return stats::Decision::kFails;
    all_meet = all_meet && r.decision == stats::Decision::kMeets;
  }
  return all_meet ? stats::Decision::kMeets : stats::Decision::kInconclusive;
}

bool Certified(const CampaignAnalysis& a) { return CertificationDecision(a) == stats::Decision::kMeets; }

int CertifyExitCode(const CampaignAnalysis& a) {
  switch (CertificationDecision(a)) {
    case stats::Decision::kMeets: return 0;
    case stats::Decision::kFails: return 1;
    case stats::Decision::kInconclusive: return kExitInconclusive;
  }
  return kExitInconclusive;
}

std::string VerdictWord(const RequirementSummary& r) {
  if (!r.decision) return "no bound";
  switch (*r.decision) {
    case stats::Decision::kMeets: return "meets";
    case stats::Decision::kFails: return "FAILS";
    case stats::Decision::kInconclusive: return "inconclusive";
  }
  return "inconclusive";
}

std::string FailsAtText(const RequirementSummary& r) {
  if (!r.decision || r.n == 0) return "-";
  if (!r.failures_to_fail) return "never";
  return ">= " + std::to_string(*r.failures_to_fail) + " (" + FormatProbability(static_cast<double>(*r.failures_to_fail) /
                                                                             static_cast<double>(r.n)) + ")";
}

std::string CertifyTable(const CampaignAnalysis& a) {
  std::ostringstream os;
  os << "certify " << CampaignLine(a) << "\n";
  os << "database " << a.db_path << ": " << a.n << " episodes";
  if (a.n != a.manifest.episodes) os << " (INCOMPLETE: " << a.manifest.episodes << " planned)";
  os << ", seed " << a.manifest.seed << ", config " << a.manifest.config_hash << "\n";
  os << "requirements from " << a.requirements_origin << "\n";
  os << "bounds: exact one-sided Clopper-Pearson lower and upper bounds on the failure probability at "
     << FormatG(100.0 * a.confidence, 4) << " % confidence each; meets: p_U <= allowed, FAILS: p_L > allowed "
     << "(shown to exceed it), inconclusive: neither\n\n";
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"requirement", "monitor", "k / n", "p_L", "p_U", "allowed", "verdict",
                  "failure-free episodes to meet", "fails at k (rate)"});
  for (const auto& r : a.requirements) {
    std::string kn = std::to_string(r.k) + " / " + std::to_string(r.n);
    if (r.missing) kn += " (" + std::to_string(r.missing) + " w/o verdict)";
    rows.push_back({r.target.id, r.target.monitor, kn, FormatProbability(r.lower_bound), FormatProbability(r.upper_bound),
                    r.target.max_failure_probability
                        ? FormatProbability(*r.target.max_failure_probability)
                        : "-",
                    VerdictWord(r), NeededText(r), FailsAtText(r)});
  }
  os << Columns(rows) << "\n";
  auto count = [&](stats::Decision d) {
    return std::count_if(a.requirements.begin(), a.requirements.end(),
                         [d](const RequirementSummary& r) { return r.decision == d; });
  };
  switch (CertificationDecision(a)) {
    case stats::Decision::kMeets:
      os << "CERTIFIED: every requirement meets its bound.\n";
      break;
    case stats::Decision::kFails:
      os << "NOT CERTIFIED: " << count(stats::Decision::kFails) << " of " << a.requirements.size()
         << " requirements are shown to exceed their bound.\n";
      break;
    case stats::Decision::kInconclusive:
      os << "NOT YET DECIDED: " << count(stats::Decision::kInconclusive) << " of " << a.requirements.size()
         << " requirements neither meet nor are shown to exceed their bound; run more episodes "
         << "(exit " << kExitInconclusive << ").\n";
      break;
  }
  return os.str();
}

nlohmann::json CertifyJson(const CampaignAnalysis& a) {
  nlohmann::json j;
  j["format"] = "gaitproof-certify-1";
  j["database"] = a.db_path;
  j["campaign"] = a.manifest.campaign_name;
  j["config_hash"] = a.manifest.config_hash;
  j["episodes"] = a.n;
  j["episodes_planned"] = a.manifest.episodes;
  j["confidence"] = a.confidence;
  j["method"] = "exact one-sided Clopper-Pearson upper bound";
  j["requirements_origin"] = a.requirements_origin;
  j["passed"] = Certified(a);
  j["decision"] = stats::DecisionName(CertificationDecision(a));
  nlohmann::json reqs = nlohmann::json::array();
  for (const auto& r : a.requirements) {
    nlohmann::json o;
    o["id"] = r.target.id;
    o["monitor"] = r.target.monitor;
    o["k"] = r.k;
    o["n"] = r.n;
    o["missing"] = r.missing;
    o["upper_bound"] = r.upper_bound;
    o["max_failure_probability"] = r.target.max_failure_probability
                                       ? nlohmann::json(*r.target.max_failure_probability)
                                       : nlohmann::json(nullptr);
    o["meets"] = r.meets ? nlohmann::json(*r.meets) : nlohmann::json(nullptr);
    o["lower_bound"] = r.lower_bound;
    o["decision"] = r.decision ? nlohmann::json(stats::DecisionName(*r.decision)) : nlohmann::json(nullptr);
    o["failures_to_fail"] = r.failures_to_fail ? nlohmann::json(*r.failures_to_fail) : nlohmann::json(nullptr);
    o["episodes_still_needed"] = r.still_needed ? nlohmann::json(*r.still_needed) : nlohmann::json(nullptr);
    reqs.push_back(std::move(o));
  }
  j["requirements"] = std::move(reqs);
  return j;
}

EstimateRecord LoadEstimateRecord(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path + ": no such estimate file (expected DIR/estimate.json written by gaitproof estimate)");
  nlohmann::json j;
  try {
    std::ifstream f(path);
    j = nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not JSON (" + e.what() + ")");
  }
  auto need = [&](const nlohmann::json& o, const char* key, const std::string& where) -> const nlohmann::json& {
    if (!o.is_object() || !o.contains(key)) throw InputError(path + ": '" + where + key + "': missing (not an estimate.json)");
    return o[key];
  };
  EstimateRecord r;
  r.path = path;
  try {
    r.requirement = need(j, "requirement", "").get<std::string>();
    r.campaign = need(j, "campaign", "").get<std::string>();
    const nlohmann::json& e = need(j, "estimate", "");
    r.method = need(e, "method", "estimate.").get<std::string>();
    r.converged = need(e, "converged", "estimate.").get<bool>();
    r.episodes = need(e, "episodes", "estimate.").get<std::int64_t>();
    if (r.converged) {
      r.probability = need(e, "probability", "estimate.").get<double>();
      const nlohmann::json& iv = need(e, "interval", "estimate.");
      r.lo = need(iv, "lo", "estimate.interval.").get<double>();
      r.hi = need(iv, "hi", "estimate.interval.").get<double>();
      r.confidence = need(iv, "confidence", "estimate.interval.").get<double>();
      r.interval = need(iv, "definition", "estimate.interval.").get<std::string>();
    }
  } catch (const nlohmann::json::type_error& e) {
    throw InputError(path + ": a value has the wrong type (" + e.what() + ")");
  }
  return r;
}

namespace {

std::string EstimatesText(const std::vector<EstimateRecord>& es, const std::string& campaign) {
  if (es.empty()) return {};
  std::ostringstream os;
  os << "\nEstimates beside the verdict (evidence, not certificates):\n";
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"requirement", "method", "estimate", "interval", "episodes", "campaign"});
  for (const auto& e : es)
    rows.push_back({e.requirement, e.method, e.converged ? FormatProbability(e.probability) : "none",
                    e.converged ? FormatG(100.0 * e.confidence, 3) + " % [" + FormatProbability(e.lo) + ", " +
                                      FormatProbability(e.hi) + "]"
                                : "-",
                    std::to_string(e.episodes), e.campaign == campaign ? e.campaign : e.campaign + " (another campaign)"});
  os << Columns(rows);
  for (const auto& e : es)
    if (e.converged) os << e.requirement << " " << e.method << ": " << e.interval << "\n";
  os << kEstimateIsNotACertificate << "\n";
  return os.str();
}

}  // namespace

int RunCertify(const CertifyOptions& options, std::ostream& out) {
  std::vector<EstimateRecord> estimates;
  for (const std::string& p : options.estimates) estimates.push_back(LoadEstimateRecord(p));
  std::optional<RequirementTargets> targets;
  if (!options.spec_file.empty()) targets = LoadSpecTargets(options.spec_file);
  const CampaignAnalysis a = AnalyzeDatabase(options.db_path, targets);
  RefuseSweep(a, "certify");
  for (const auto& r : a.requirements)
    if (!r.target.max_failure_probability)
      throw InputError(a.requirements_origin + ": requirement '" + r.target.id +
                       "' has no max_failure_probability to certify against; pass --spec FILE");
  if (a.requirements.empty())
    throw InputError(options.db_path + ": no requirements to certify (no verdicts and no requirement set)");
  if (options.json) {
    nlohmann::json j = CertifyJson(a);
    if (!estimates.empty()) {
      nlohmann::json ej = nlohmann::json::array();
      for (const auto& e : estimates)
        ej.push_back({{"file", e.path}, {"requirement", e.requirement}, {"campaign", e.campaign}, {"method", e.method},
                      {"converged", e.converged}, {"probability", e.probability}, {"lo", e.lo}, {"hi", e.hi},
                      {"confidence", e.confidence}, {"interval", e.interval}, {"episodes", e.episodes},
                      {"is_certificate", false}});
      j["estimates"] = std::move(ej);
      j["estimates_note"] = kEstimateIsNotACertificate;
    }
    out << j.dump(2) << "\n";
  } else {
    out << CertifyTable(a) << EstimatesText(estimates, a.manifest.campaign_name);
  }
  return CertifyExitCode(a);
}

}  // namespace gaitproof
