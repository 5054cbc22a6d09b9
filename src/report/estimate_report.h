#pragma once
/// The rare-event estimate's page (estimate.html): the estimate with its interval and how the
/// method defines it, the episodes it took beside plain Monte Carlo's, the levels of subset
/// simulation, and the failure samples' scenarios with their replay commands. Drawn from the
/// run_info "estimate" record of a results database (src/analysis/estimate.h writes it).
#include <string>

#include "store/store.h"

namespace gaitproof {

/// The two sentences every page showing an estimate carries (estimate.html, certify).
extern const char* const kEstimateIsNotACertificate;

/// Writes `dir`/estimate.html for a database holding an estimate; returns its path, or an empty
/// string when the database holds none.
std::string WriteEstimateReport(const ResultStore& store, const std::string& dir);

}  // namespace gaitproof
