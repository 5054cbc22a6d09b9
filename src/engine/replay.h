#pragma once
/// Replaying a stored episode: the one place that turns a row of a results database back into
/// the episode that made it (`gaitproof replay`, the reports' traces and replay pages, and the
/// public API's ReplayEpisode all call it).
#include <cstdint>
#include <string>

#include "store/result.h"
#include "store/trace.h"

namespace gaitproof {

/// Re-runs episode `index` of the results database at `db_path` from its stored campaign (which
/// must hash to the manifest's config_hash: RuntimeFailure otherwise), with its trace into `trace`
/// when not null, and returns the replayed row; `stored`, when not null, is set to the stored row.
///
/// A sampled run's episode is drawn again from the campaign (row p·E + i of a sweep: episode i of
/// point p, marked as the sweep marks it); an index outside the run's episodes is an InputError
/// naming `--episode`. A database of chosen episodes replays the row's stored scenario, at the
/// row's own values of the sweep's axes for a sensitivity design row; a missing row or a row
/// without a scenario is an InputError naming the database and the episode.
EpisodeResult ReplayStoredEpisode(const std::string& db_path, std::int64_t index, Trace* trace, EpisodeResult* stored);

/// Whether a replayed row reproduces the stored one: the same export record and, for a row that
/// kept its scenario, the same scenario served again.
bool Reproduces(const EpisodeResult& stored, const EpisodeResult& replayed);

}  // namespace gaitproof
