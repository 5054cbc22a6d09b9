#pragma once
/// The push-recovery envelope's page (envelope.html): per phase, a polar figure of the largest
/// impulse survived against push direction, with the smallest impulse that fell, the LIPM
/// capture-region prediction where there is one, and the non-monotone cells marked. Drawn from
/// the run_info "envelope" record of a results database (src/analysis/envelope.h writes it).
#include <nlohmann/json.hpp>
#include <string>

#include "store/store.h"

namespace gaitproof {

/// The page, self-contained (inline SVG). `db_path` names the database for the replay commands.
std::string EnvelopeHtml(const Manifest& manifest, const nlohmann::json& envelope, const std::string& db_path);

/// Writes `dir`/envelope.html for a database holding an envelope; returns its path, or an
/// empty string when the database holds none.
std::string WriteEnvelopeReport(const ResultStore& store, const std::string& dir);

}  // namespace gaitproof
