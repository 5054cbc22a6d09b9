#include "report/summary.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "report/certify.h"
#include "report/io.h"
#include "report/sweep_report.h"

namespace gaitproof {

namespace {

nlohmann::json FiniteOrNull(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;
}

template <class T>
nlohmann::json OptionalJson(const std::optional<T>& v) {
  if (!v) return nullptr;
  return *v;
}


std::string IndexList(const std::vector<std::int64_t>& v, std::size_t limit) {
  std::ostringstream os;
  for (std::size_t i = 0; i < v.size() && i < limit; ++i) os << (i ? ", " : "") << v[i];
  if (v.size() > limit) os << ", … (" << v.size() - limit << " more)";
  return os.str();
}

}  // namespace

std::string CampaignLine(const CampaignAnalysis& a) {
  std::string s = "'" + a.manifest.campaign_name + "'";
  const std::string& plant = a.campaign.plant;
  const std::string& controller = a.campaign.controller_kind;
  if (!plant.empty()) s += ", plant " + plant;
  if (!controller.empty()) s += ", controller " + controller;
  return s;
}

nlohmann::json SummaryJson(const CampaignAnalysis& a) {
  const auto& m = a.manifest;
  nlohmann::json j;
  j["format"] = "gaitproof-summary-1";
  j["database"] = a.db_path;
  nlohmann::json campaign;
  campaign["name"] = m.campaign_name;
  campaign["description"] = a.campaign.description;
  campaign["plant"] = a.campaign.plant;
  campaign["controller"] = a.campaign.controller;
  campaign["duration_s"] = a.campaign.duration_s;
  campaign["episodes_planned"] = m.episodes;
  campaign["seed"] = m.seed;
  j["campaign"] = campaign;
  nlohmann::json prov;
  prov["config_hash"] = m.config_hash;
  prov["protocol_hash"] = ProtocolHash(ProtocolOf(a.campaign));
  prov["code_version"] = m.code_version;
  prov["created_utc"] = m.created_utc;
  prov["build"] = m.provenance;
  j["provenance"] = prov;
  j["complete"] = a.n == m.episodes;

  nlohmann::json ep;
  ep["n"] = a.n;
  ep["status"] = a.status_counts;
  ep["falls"] = a.falls;
  ep["unattributed_falls"] = a.unattributed_falls;
  ep["survived"] = a.survived;
  ep["survival_rate"] = a.n ? nlohmann::json(static_cast<double>(a.survived) / static_cast<double>(a.n))
                            : nlohmann::json(nullptr);
  ep["survival_interval"] = {{"confidence", a.confidence},
                             {"method", "Clopper-Pearson exact, two-sided"},
                             {"lo", a.survival_interval.lo},
                             {"hi", a.survival_interval.hi}};
  j["episodes"] = ep;
  j["worst_episode"] = OptionalJson(a.worst_episode);

  j["certification"] = {{"confidence", a.confidence},
                        {"method", "exact one-sided Clopper-Pearson upper bound"},
                        {"requirements_origin", a.requirements_origin},
                        {"decision", stats::DecisionName(CertificationDecision(a))}};
  nlohmann::json reqs = nlohmann::json::array();
  for (const auto& r : a.requirements) {
    nlohmann::json o;
    o["id"] = r.target.id;
    o["monitor"] = r.target.monitor;
    o["unit"] = r.unit;
    o["k"] = r.k;
    o["n"] = r.n;
    o["missing"] = r.missing;
    o["failure_rate"] = r.n ? nlohmann::json(static_cast<double>(r.k) / static_cast<double>(r.n))
                            : nlohmann::json(nullptr);
    o["upper_bound"] = r.upper_bound;
    o["max_failure_probability"] = OptionalJson(r.target.max_failure_probability);
    o["meets"] = OptionalJson(r.meets);
    o["lower_bound"] = r.lower_bound;
    o["decision"] = r.decision ? nlohmann::json(stats::DecisionName(*r.decision)) : nlohmann::json(nullptr);
    o["failures_to_fail"] = OptionalJson(r.failures_to_fail);
    o["episodes_still_needed"] = OptionalJson(r.still_needed);
    o["worst_margin"] = FiniteOrNull(r.worst_margin);
    o["worst_episode"] = OptionalJson(r.worst_episode);
    o["t_worst_s"] = r.worst_episode ? nlohmann::json(r.t_worst_s) : nlohmann::json(nullptr);
    o["first_violation"] = {{"n", r.n_violation_times},
                            {"earliest_s", OptionalJson(r.earliest_violation_s)},
                            {"earliest_episode", OptionalJson(r.earliest_violation_episode)},
                            {"median_s", OptionalJson(r.median_violation_s)}};
    o["failing_episodes"] = r.failing_episodes;
    reqs.push_back(std::move(o));
  }
  j["requirements"] = std::move(reqs);
  if (a.falls > 0) {
    const FallWarnings w = FallLeadTimes(a);
    nlohmann::json fw;
    fw["falls"] = w.falls.size();
    fw["violated_before_the_fall"] = w.warned;
    fw["lead_time_s"] = w.warned ? nlohmann::json{{"min", w.min_lead_s}, {"median", w.median_lead_s_all}, {"max", w.max_lead_s}}
                                 : nlohmann::json(nullptr);
    nlohmann::json per = nlohmann::json::object();
    for (std::size_t r = 0; r < a.requirements.size(); ++r)
      per[a.requirements[r].target.id] = {{"falls", w.warned_by[r]}, {"median_lead_time_s", FiniteOrNull(w.median_lead_s[r])}};
    fw["by_requirement"] = std::move(per);
    nlohmann::json unwarned = nlohmann::json::array();
    for (const FallWarning& f : w.falls)
      if (!f.lead_s) unwarned.push_back(f.episode);
    fw["falls_without_earlier_violation"] = std::move(unwarned);
    j["fall_warnings"] = std::move(fw);
  }
  return j;
}

std::string SummaryMarkdown(const CampaignAnalysis& a) {
  const auto& m = a.manifest;
  std::ostringstream md;
  md << "# gaitproof summary: " << m.campaign_name << "\n\n";
  const std::string& desc = a.campaign.description;
  if (!desc.empty()) md << desc << "\n\n";
  md << "| | |\n|---|---|\n";
  md << "| campaign | " << CampaignLine(a) << " |\n";
  md << "| database | `" << a.db_path << "` |\n";
  md << "| config hash | `" << m.config_hash << "` |\n";
  md << "| protocol hash | `" << ProtocolHash(ProtocolOf(a.campaign)) << "` |\n";
  md << "| code version | `" << m.code_version << "` |\n";
  md << "| created (UTC) | " << m.created_utc << " |\n";
  md << "| seed | " << m.seed << " |\n";
  md << "| episodes | " << a.n << " of " << m.episodes << " planned"
     << (a.n == m.episodes ? "" : " (**incomplete run**)") << " |\n\n";

  md << "## Episodes\n\n";
  md << "Status: ";
  bool first = true;
  for (const auto& [status, count] : a.status_counts) {
    md << (first ? "" : ", ") << status << " " << count;
    first = false;
  }
  md << ". Falls: " << a.falls;
  if (a.unattributed_falls) md << " (" << a.unattributed_falls << " with no push before them)";
  md << ".\n\n";
  if (a.n) {
    md << "Survival (no fall, status ok): " << a.survived << " / " << a.n << " = "
       << FormatF(100.0 * static_cast<double>(a.survived) / static_cast<double>(a.n), 2) << " %, "
       << FormatG(100.0 * a.confidence, 3) << " % Clopper-Pearson interval ["
       << FormatF(100.0 * a.survival_interval.lo, 2) << " %, "
       << FormatF(100.0 * a.survival_interval.hi, 2) << " %].\n\n";
  }

  md << "## Requirements\n\n";
  md << "Failure bounds: exact one-sided Clopper-Pearson lower and upper bounds p_L, p_U at "
     << FormatG(100.0 * a.confidence, 3) << " % confidence each (requirements from "
     << a.requirements_origin << "). Verdict: meets when p_U ≤ allowed, FAILS when p_L > allowed "
     << "(shown to exceed it), inconclusive when neither. An episode with no verdict counts as a failure.\n\n";
  md << "| requirement | monitor | k / n | p_L | p_U | allowed | verdict | further episodes needed | "
        "worst margin | worst episode | first violation (earliest / median) |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : a.requirements) {
    md << "| " << r.target.id << " | " << r.target.monitor << " | " << r.k << " / " << r.n
       << (r.missing ? " (" + std::to_string(r.missing) + " without verdict)" : "") << " | "
       << FormatProbability(r.lower_bound) << " | " << FormatProbability(r.upper_bound) << " | "
       << (r.target.max_failure_probability ? FormatProbability(*r.target.max_failure_probability) : "—")
       << " | " << VerdictWord(r) << " | "
       << (r.still_needed ? (*r.still_needed ? "≥ " + std::to_string(*r.still_needed) : std::string("0")) : "—") << " | "
       << (std::isfinite(r.worst_margin) ? FormatG(r.worst_margin, 4) + " " + r.unit : "—") << " | "
       << (r.worst_episode ? std::to_string(*r.worst_episode) : "—") << " | ";
    if (r.earliest_violation_s)
      md << FormatG(*r.earliest_violation_s, 4) << " s (ep. " << *r.earliest_violation_episode
         << ") / " << FormatG(*r.median_violation_s, 4) << " s";
    else
      md << "—";
    md << " |\n";
  }
  md << "\n";
  for (const auto& r : a.requirements) {
    if (r.failing_episodes.empty()) continue;
    md << "- " << r.target.id << " fails in episodes " << IndexList(r.failing_episodes, 20) << "\n";
  }
  if (a.falls > 0) {
    const FallWarnings w = FallLeadTimes(a);
    md << "## Falls and the violations before them\n\n";
    md << w.warned << " of " << w.falls.size() << " falls were preceded by a violation of another requirement";
    if (w.warned)
      md << "; lead time (fall − first violation) min " << FormatG(w.min_lead_s, 4) << " s, median "
         << FormatG(w.median_lead_s_all, 4) << " s, max " << FormatG(w.max_lead_s, 4) << " s";
    md << ".\n\n| requirement | falls it was violated before | median lead time |\n|---|---|---|\n";
    for (std::size_t r = 0; r < a.requirements.size(); ++r)
      md << "| " << a.requirements[r].target.id << " | " << w.warned_by[r] << " / " << w.falls.size() << " | "
         << (std::isfinite(w.median_lead_s[r]) ? FormatG(w.median_lead_s[r], 4) + " s" : std::string("—")) << " |\n";
    md << "\n";
  }
  if (a.worst_episode) {
    md << "\nWorst episode (most negative normalised margin): " << *a.worst_episode
       << ". Replay it: `gaitproof replay " << a.db_path << " --episode " << *a.worst_episode
       << " --trace episode_" << *a.worst_episode << ".csv`\n";
  }
  return md.str();
}

std::string JunitXml(const CampaignAnalysis& a) {
  std::int64_t failures = 0;
  std::int64_t skipped = 0;
  for (const auto& r : a.requirements) {
    if (r.decision == stats::Decision::kFails) ++failures;
    else if (r.decision != stats::Decision::kMeets) ++skipped;  // no bound, or not yet decided
  }
  const std::string tests = std::to_string(a.requirements.size());
  const std::string suite = XmlEscape(a.manifest.campaign_name);
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<testsuites name=\"gaitproof\" tests=\"" << tests << "\" failures=\"" << failures
    << "\" errors=\"0\" skipped=\"" << skipped << "\">\n";
  x << "  <testsuite name=\"" << suite << "\" tests=\"" << tests << "\" failures=\"" << failures
    << "\" errors=\"0\" skipped=\"" << skipped << "\" time=\"0\"";
  if (!a.manifest.created_utc.empty()) x << " timestamp=\"" << XmlEscape(a.manifest.created_utc) << "\"";
  x << ">\n";
  x << "    <properties>\n";
  auto prop = [&](const std::string& k, const std::string& v) {
    x << "      <property name=\"" << XmlEscape(k) << "\" value=\"" << XmlEscape(v) << "\"/>\n";
  };
  prop("database", a.db_path);
  prop("config_hash", a.manifest.config_hash);
  prop("code_version", a.manifest.code_version);
  prop("seed", std::to_string(a.manifest.seed));
  prop("episodes", std::to_string(a.n));
  prop("confidence", FormatG(a.confidence, 6));
  x << "    </properties>\n";
  for (const auto& r : a.requirements) {
    std::ostringstream detail;
    detail << r.k << " failures in " << r.n << " episodes; one-sided Clopper-Pearson p_L = "
           << FormatProbability(r.lower_bound) << ", p_U = " << FormatProbability(r.upper_bound) << " at "
           << FormatG(100.0 * a.confidence, 3) << " %";
    if (r.target.max_failure_probability)
      detail << ", allowed " << FormatProbability(*r.target.max_failure_probability);
    if (r.still_needed && *r.still_needed > 0)
      detail << "; at least " << *r.still_needed << " further failure-free episodes needed";
    x << "    <testcase name=\"" << XmlEscape(r.target.id) << "\" classname=\"gaitproof." << suite
      << "." << XmlEscape(r.target.monitor) << "\" time=\"0\"";
    if (r.decision == stats::Decision::kMeets) {
      x << ">\n      <system-out>" << XmlEscape(detail.str()) << "</system-out>\n    </testcase>\n";
    } else if (r.decision == stats::Decision::kInconclusive) {
      x << ">\n      <skipped message=\"inconclusive: " << XmlEscape(detail.str()) << "\"/>\n"
        << "      <system-out>" << XmlEscape(detail.str()) << "</system-out>\n    </testcase>\n";
    } else if (!r.decision) {
      x << ">\n      <skipped message=\"no max_failure_probability in the requirement set\"/>\n"
        << "      <system-out>" << XmlEscape(detail.str()) << "</system-out>\n    </testcase>\n";
    } else {
      x << ">\n      <failure type=\"bound_not_met\" message=\"" << XmlEscape(detail.str()) << "\">"
        << XmlEscape("failing episodes: " + IndexList(r.failing_episodes, 50)) << "</failure>\n"
        << "    </testcase>\n";
    }
  }
  x << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

void WriteSummaryFiles(const CampaignAnalysis& a, const std::string& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw RuntimeFailure(out_dir + ": cannot create the output folder: " + ec.message());
  const std::filesystem::path dir(out_dir);
  WriteFileAtomically((dir / "summary.json").string(), SummaryJson(a).dump(2) + "\n");
  WriteFileAtomically((dir / "summary.md").string(), SummaryMarkdown(a));
  (void)WriteSweepReport(a, out_dir);
}

void WriteSummaryFiles(const ResultStore& store, const std::string& out_dir) {
  WriteSummaryFiles(Analyze(store), out_dir);
}

}  // namespace gaitproof
