#pragma once
/// The falsification's page (falsify.html): the convergence figure (best robustness against
/// episodes), the falsifying episode with its replay command and its pushes. Drawn from the
/// run_info "falsify" record of a results database (src/analysis/falsify.h writes it).
#include <string>

#include "store/store.h"

namespace gaitproof {

/// Writes `dir`/falsify.html for a database holding a falsification; returns its path, or an
/// empty string when the database holds none.
std::string WriteFalsifyReport(const ResultStore& store, const std::string& dir);

}  // namespace gaitproof
