#pragma once
/// The push-recovery envelope's page (envelope.html): per phase, a polar figure of the largest
/// impulse survived against push direction, with the smallest impulse that fell, the LIPM
/// capture-region prediction where there is one, and the non-monotone cells marked. Drawn from
/// the run_info "envelope" record of a results database (src/analysis/envelope.h writes it).
#include <nlohmann/json.hpp>
#include <string>

#include "report/replay_page.h"
#include "store/store.h"

namespace gaitproof {

/// The page, self-contained (inline SVG). `db_path` names the database for the replay commands.
/// With `links`, each cell's deciding episodes (the largest impulse survived, the smallest that
/// fell) link their replay pages (docs/replay.md §3).
std::string EnvelopeHtml(const Manifest& manifest, const nlohmann::json& envelope, const std::string& db_path,
                         ReplayLinks* links = nullptr, const std::string& page_dir = ".");

/// Writes `dir`/envelope.html for a database holding an envelope; returns its path, or an
/// empty string when the database holds none. `replay_command`, when given, is set to the
/// command that writes the replay pages the page links (empty when it links none).
std::string WriteEnvelopeReport(const ResultStore& store, const std::string& dir, std::string* replay_command = nullptr);

/// Two envelopes side by side (e.g. one controller on two plants): for every phase both have,
/// one polar figure with both boundaries overlaid, and per direction both have, the two
/// impulses survived and their ratio (second / first).
struct EnvelopeComparison {
  std::string html;   ///< envelope_compare.html
  std::string csv;    ///< direction_deg,phase,<a>_impulse_max_Ns,<b>_impulse_max_Ns,ratio
  std::size_t common_cells{0};
  double median_ratio{0.0};
};
/// `a` and `b` are envelope.json records, `label_a` and `label_b` their names. Throws
/// InputError naming `source_a`/`source_b` when a record is not an envelope or the two share no
/// cell.
EnvelopeComparison CompareEnvelopes(const nlohmann::json& a, const std::string& label_a, const std::string& source_a,
                                    const nlohmann::json& b, const std::string& label_b, const std::string& source_b);

}  // namespace gaitproof
