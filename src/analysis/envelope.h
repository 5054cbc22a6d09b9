#pragma once
/// Push-recovery envelopes (docs/search.md §1): for each push direction θ and step phase φ,
/// the largest impulse the controller survives, found by bracketing and bisection on chosen
/// scenarios run through the one episode loop.
///
/// The push: one per episode, horizontal, through the COM (the campaign's first push fault,
/// its channel and profile), lasting the campaign push's duration, starting at phase φ of the
/// step that begins at that fault's first trigger firing (t_exchange + φ·T_nominal). θ is the
/// world-frame azimuth (0° = +x, the walking direction; 90° = +y, left). Survival: no fall for
/// the rest of the episode (a solver failure or timeout counts as not survived).
///
/// Search, per cell: start at a guess (the boundary extrapolated linearly from the two
/// previous directions, or the LIPM capture-region prediction for the first direction, or half
/// the maximum), bracket with steps doubling from 2·resolution, bisect to the resolution, then
/// probe once at 1.5× the smallest fall. A survived probe (a harder push survived where a softer one
/// fell) flags the cell non-monotone and searches above it for the next fall (up to three more
/// episodes); the reported impulse_max is always the largest impulse survived below the
/// smallest one that fell. Cells of one phase form a chain over the
/// directions (each warm-started from the previous); the chains of all phases run as one batch
/// per step on the episode pool.
///
/// Every episode is kept in a results database of kind "envelope" (replayable), the cells in
/// envelope.csv and envelope.json, and the database's run_info "envelope" (what the report
/// draws its polar figures from).
#include <atomic>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/run_options.h"
#include "engine/campaign.h"

namespace gaitproof {

struct EnvelopeOptions {
  int directions{24};             ///< θ_i = 360°·i/directions
  int phases{4};                  ///< φ_j = j/phases
  double resolution_Ns{0.01};     ///< bisection stops when fall − survived ≤ this
  /// Upper end of the search [N·s]; 0: mass × 1 m/s (a push that changes the COM velocity by
  /// 1 m/s, several times what a LIPM of this height can capture).
  double max_impulse_Ns{0.0};
  /// Push length [s]; required when the campaign's push duration is not fixed.
  std::optional<double> duration_s;
  AnalysisRun run;  ///< threads, out_dir, resume, stop, where batches run (analysis/run_options.h)
};

struct EnvelopeEvaluation {
  double impulse_Ns;
  bool survived;
  std::int64_t row;   ///< the episode's row in results.db
};

struct EnvelopeCell {
  double direction_deg{0.0};
  double phase{0.0};
  double impulse_max_Ns{0.0};   ///< largest impulse survived below the smallest that fell
  double impulse_fail_Ns{std::numeric_limits<double>::infinity()};  ///< smallest that fell (inf: none up to the maximum)
  bool monotone{true};
  /// The capture-region prediction (LIPM only, else NaN): the largest impulse after which the
  /// capture point at the push's end is still in the N-step capture region of the monitor.
  double predicted_Ns{std::numeric_limits<double>::quiet_NaN()};
  std::vector<EnvelopeEvaluation> evaluations;
};

struct EnvelopeResult {
  EnvelopeOptions options;
  double duration_s{0.0};
  double max_impulse_Ns{0.0};
  std::vector<EnvelopeCell> cells;   ///< phase-major: cells[j * directions + i]
  std::int64_t episodes{0};
  std::int64_t resumed_episodes{0};  ///< episodes served from the stored rows of a resumed search
  bool interrupted{false};           ///< stopped early (options.stop): cells, csv and json not written
  double wall_time_s{0.0};
  std::string db_path, csv_path, json_path;
  nlohmann::json ToJson() const;
  /// The options that decide the search's path (stored in run_info "envelope_options").
  nlohmann::json OptionsJson() const;
};

/// The campaign the envelope's scenarios are checked against and stored with: the campaign
/// with its first push fault's force replaced by an impulse in [0, max] N·s in any direction
/// (elevation 0) of the fixed duration. Throws InputError naming the option or key.
Campaign EnvelopeCampaign(const Campaign& c, const EnvelopeOptions& o, std::size_t* push_fault);

/// Runs the envelope into options.out_dir (created; results.db must not exist there). Throws
/// InputError for bad options (naming them) before anything is written.
EnvelopeResult RunEnvelope(const Campaign& c, const EnvelopeOptions& options);

/// One cell's search on an outcome function (survived?), for tests and for RunEnvelope: the
/// same state machine, driven one impulse at a time.
class CellSearch {
 public:
  CellSearch(double guess_Ns, double max_Ns, double resolution_Ns, bool warm);
  bool done() const { return done_; }
  double next() const { return next_; }
  void Record(double impulse_Ns, bool survived, std::int64_t row = -1);
  /// Fills impulse_max, impulse_fail, monotone and evaluations.
  void Fill(EnvelopeCell* cell) const;

 private:
  enum class Stage { kBracket, kBisect, kProbe, kAbove };
  double max_, res_;
  double s_{0.0};                                           // largest survived below f_
  double f_{std::numeric_limits<double>::infinity()};       // smallest fell
  double step_;
  double next_;
  Stage stage_{Stage::kBracket};
  bool done_{false};
  bool monotone_{true};
  int above_left_{3};
  std::vector<EnvelopeEvaluation> evals_;
  void AfterBracket();
  bool Resolved(double width) const;
};

}  // namespace gaitproof
