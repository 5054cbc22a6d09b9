#pragma once
/// The gates of `report` and `compare` on what a database holds: a run still writing it (its
/// folder's lock is held, store/folder_lock.h) or a sampled run that stopped before its last
/// episode (killed, interrupted) would otherwise be judged on part of its episodes.
#include <ostream>
#include <string>

namespace gaitproof {

struct CompletenessPolicy {
  /// Refuse a sampled database that is not marked complete (compare, report --baseline).
  bool refuse_incomplete{true};
  /// --allow-incomplete: go on, saying so loudly on `out` and stderr.
  bool allow_incomplete{false};
  /// The command and the option that overrides, for messages ("compare", "report --baseline").
  std::string command;
};

/// Throws InputError (exit 2) for a database that a run is still writing, or, under
/// `refuse_incomplete`, for an incomplete sampled one: the message says how many of how many
/// episodes are stored and how to resume. With `allow_incomplete` it writes a WARNING instead.
/// Never takes the writer's lock and never blocks it.
void CheckCompleteness(const std::string& db_path, const CompletenessPolicy& policy, std::ostream& out);

}  // namespace gaitproof
