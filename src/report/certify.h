#pragma once
/// `gaitproof certify DB [--spec FILE] [--json]` (docs/monitors.md §5.1): per requirement, k
/// failures in n episodes, the exact one-sided Clopper-Pearson lower and upper bounds p_L, p_U
/// at the spec's confidence, the bound the spec allows, and a decision: meets (p_U ≤ bound),
/// fails (p_L > bound: the requirement is shown to be violated) or inconclusive (neither), with
/// the further failure-free episodes that would be needed to meet it (a lower bound: it assumes
/// none of them fails) and the failure count in these episodes at which it would fail.
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "report/analysis.h"

namespace gaitproof {

struct CertifyOptions {
  std::string db_path;
  /// spec/requirements/*.yaml overriding the manifest's requirement set; empty = the manifest's.
  std::string spec_file;
  bool json{false};  ///< JSON on the output instead of the table
  /// estimate.json files (`gaitproof estimate`) shown beside the verdict, labelled as estimates;
  /// they never change it or the exit code.
  std::vector<std::string> estimates;
};

/// An estimate read back for display: its requirement, method, campaign and figures.
struct EstimateRecord {
  std::string path, requirement, campaign, method, interval;
  bool converged{false};
  double probability{0.0}, lo{0.0}, hi{1.0}, confidence{0.95};
  std::int64_t episodes{0};
};
/// Reads DIR/estimate.json (InputError naming the file and the key when it is not one).
EstimateRecord LoadEstimateRecord(const std::string& path);

/// Loads the targets of `spec_file` (LoadRequirementSet; bad files are InputErrors).
RequirementTargets LoadSpecTargets(const std::string& spec_file);

/// The certification table for people.
std::string CertifyTable(const CampaignAnalysis& a);
/// The same as JSON ("format": "gaitproof-certify-1", "passed", "requirements": [...]).
nlohmann::json CertifyJson(const CampaignAnalysis& a);
/// The exit code of a certification that is not yet decided: no requirement is shown to exceed
/// its bound, and not all are shown to meet it (0 is certified, 1 a shown failure, 2 bad input,
/// 3 a runtime failure).
constexpr int kExitInconclusive = 4;

/// meets when every requirement meets its bound, fails when any is shown to exceed it,
/// inconclusive otherwise (or without requirements).
stats::Decision CertificationDecision(const CampaignAnalysis& a);
/// True when every requirement has a bound and meets it.
bool Certified(const CampaignAnalysis& a);
/// 0 certified, 1 a requirement shown to exceed its bound, kExitInconclusive otherwise.
int CertifyExitCode(const CampaignAnalysis& a);
/// A requirement's verdict in the tables: "meets", "FAILS", "inconclusive" or "no bound".
std::string VerdictWord(const RequirementSummary& r);

/// Runs the command: writes the table (or JSON) to `out`, returns CertifyExitCode. Throws InputError for a missing or foreign database, a bad spec, or a requirement
/// set without bounds.
int RunCertify(const CertifyOptions& options, std::ostream& out);

}  // namespace gaitproof
