#pragma once
/// `gaitproof replay ... --html`: the episode replay page (report/replay_page.h, docs/replay.md)
/// of one episode, of one episode on two databases (`--against`), or of a list of episodes
/// (`--episodes I,J,... --html-dir DIR`).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "store/result.h"
#include "store/trace.h"

namespace gaitproof {

/// Re-runs episode `index` of `db_path` with its trace; returns the replayed row and sets
/// `stored` to the stored one.
using EpisodeReplayer =
    std::function<EpisodeResult(const std::string& db_path, std::int64_t index, Trace* trace, EpisodeResult* stored)>;

/// Refuses (InputError naming it) an output file whose folder does not exist or cannot be
/// written, before anything runs.
void CheckOutputFile(const std::string& path);

/// Writes the page of episode `index` of `db_path`, already replayed into `trace` and `result`;
/// with `against_db`, the same episode of that database beside it on one clock with their first
/// differing event marked. Throws InputError for a database that lacks the episode or its
/// scenario, RuntimeFailure for a build without the page or a failed write.
void WriteReplayPage(const std::string& db_path, std::int64_t index, const Trace& trace, const EpisodeResult& result,
                     const std::string& against_db, const EpisodeReplayer& replay, const std::string& html_path);

/// `--episodes I,J,... --html-dir DIR`: replays each episode of `db_path` and writes its page as
/// DIR/ReplayPageFileName(i) (DIR created if absent). Checks every index before replaying any.
/// Returns how many of them reproduce their row.
std::size_t WriteReplayPages(const std::string& db_path, const std::vector<std::int64_t>& episodes,
                             const std::string& dir, const std::string& against_db, const EpisodeReplayer& replay);

}  // namespace gaitproof
