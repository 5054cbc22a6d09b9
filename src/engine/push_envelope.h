#pragma once
/// A measured push-recovery envelope as a campaign holds it (docs/search.md §1 says how one is
/// measured; §"Envelope-relative pushes" there how a campaign draws from it): the
/// boundary impulse of every (direction, phase) cell of a `gaitproof envelope` run, read from
/// its envelope.json.
///
/// Cells are phase-major as in envelope.json: cell (i, j) is direction θ_i = 360°·i/directions
/// and phase φ_j = j/phases, its boundary the cell's impulse_max_Ns (the largest impulse survived
/// below the smallest that fell). Boundary(θ, φ) interpolates bilinearly, periodic in the
/// direction (θ = 360° is θ = 0°); in the phase, between φ_j and φ_{j+1}, and held at the last
/// row from φ_{phases-1} to 1 (phase 1 is the next step, a different support side, not phase 0
/// of this one).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/config.h"

namespace gaitproof {

struct EnvelopeGrid {
  int directions{0};
  int phases{0};
  double duration_s{0.0};           ///< the pushes' pulse length the envelope was measured with [s]
  std::vector<double> impulse_Ns;   ///< boundary per cell, phase-major: [j * directions + i]

  double At(int direction, int phase) const {
    return impulse_Ns[static_cast<std::size_t>(phase * directions + direction)];
  }
  /// The interpolated boundary at azimuth `direction_deg` (any turn) and `phase` in [0, 1).
  double Boundary(double direction_deg, double phase) const;
  double Min() const;
  double Max() const;
  /// The last grid phase, (phases - 1) / phases.
  double LastPhase() const { return static_cast<double>(phases - 1) / phases; }

  /// From the content of an envelope.json; throws InputError "<origin>: <key>: <what>".
  static EnvelopeGrid FromEnvelopeJson(const nlohmann::json& j, const std::string& origin);
  /// The inline form (what a resolved campaign holds): {directions, phases, duration_s,
  /// impulse_Ns: [...]}.
  void Load(const ConfigNode& n);
  nlohmann::json ToJson() const;

  /// What is wrong with the grid ("<key>: <what was expected>"), or empty when it is sound:
  /// directions and phases >= 1, duration_s > 0, one finite impulse >= 0 per cell.
  std::string Problem() const;
};

}  // namespace gaitproof
