#pragma once
/// The campaign summary for machines (summary.json), for people (summary.md) and for CI
/// (junit.xml): campaign and provenance, episode and status counts, the survival rate with its
/// two-sided Clopper-Pearson interval, and per requirement k failures in n, the one-sided
/// Clopper-Pearson bound against the spec's bound, the worst margin and the episode that
/// produced it, and first-violation times.
#include <nlohmann/json.hpp>
#include <string>

#include "report/analysis.h"
#include "store/store.h"

namespace gaitproof {

/// summary.json content ("format": "gaitproof-summary-1"). Infinite margins are null.
nlohmann::json SummaryJson(const CampaignAnalysis& a);
/// summary.md content.
std::string SummaryMarkdown(const CampaignAnalysis& a);
/// junit.xml content: a <testsuites> root holding one <testsuite> for the campaign and one
/// <testcase> per requirement; a <failure> when its bound is not met, <skipped> when the
/// requirement set gives no bound.
std::string JunitXml(const CampaignAnalysis& a);

/// Writes summary.json and summary.md into `out_dir` (created if missing), each atomically.
/// Used by `gaitproof run` at its end and by `gaitproof report`.
void WriteSummaryFiles(const ResultStore& store, const std::string& out_dir);
void WriteSummaryFiles(const CampaignAnalysis& a, const std::string& out_dir);

/// The campaign's name, description, plant and controller as one line for headers.
std::string CampaignLine(const CampaignAnalysis& a);

}  // namespace gaitproof
