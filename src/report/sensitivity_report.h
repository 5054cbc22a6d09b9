#pragma once
/// The sensitivity analysis's page (sensitivity.html): per output (the failure indicator, the
/// worst margin) a bar chart of each input's first-order and total Sobol' index with its
/// interval as whiskers, and the numbers in a table. Drawn from the run_info "sensitivity"
/// record of a results database (src/analysis/sensitivity.h writes it).
#include <string>

#include "store/store.h"

namespace gaitproof {

/// Writes `dir`/sensitivity.html for a database holding a sensitivity analysis; returns its
/// path, or an empty string when the database holds none.
std::string WriteSensitivityReport(const ResultStore& store, const std::string& dir);

}  // namespace gaitproof
