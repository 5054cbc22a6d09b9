#pragma once
/// Episodes in worker processes (docs/architecture.md §2, "isolation").
///
/// In-process, an episode that crashes (SIGSEGV, abort) takes the whole run with it, and one
/// stuck inside a plant step ignores the cooperative watchdog. An EpisodeProcess runs episodes
/// in a child process forked from the caller (the campaign is already in memory: nothing is
/// reloaded), one request at a time over a socket pair:
///
///   parent → child   request frame  (index, scenario, origin; CBOR)
///   child  → parent  result frame   (the whole EpisodeResult, ResultToWire, as CBOR)
///
/// The child runs the very same EpisodeRunner, so a row is bit-for-bit the row the episode gives
/// in-process. When the child dies mid-episode the episode's row has status "crash" and
/// figures.error names the signal (or exit code); when it exceeds the hard limit it is killed
/// and the row has status "timeout". The next request starts a fresh child. A child never
/// outlives its parent (PR_SET_PDEATHSIG), ignores SIGINT (the parent decides when to stop) and
/// leaves with _exit (no atexit handler of the parent's runs twice).
///
/// Fork safety: the child only uses the campaign (read-only), a new EpisodeRunner and its socket.
#include <atomic>
#include <optional>
#include <sys/types.h>

#include "engine/episode.h"

namespace gaitproof {

struct IsolationOptions {
  bool enabled{false};
  /// Wall-clock limit of one episode in the child [s], after which it is killed; 0: none. The
  /// runner derives it from the campaign's episode_timeout_s (HardTimeout).
  double hard_timeout_s{0.0};
  /// Once `stop` is set, an episode in flight may take this long to finish before its child is
  /// killed; a killed episode is not recorded (a resume runs it again).
  double stop_grace_s{2.0};
};

/// The hard limit for a campaign: none without episode_timeout_s, else the budget plus half of
/// it (at least 1 s more), so the cooperative watchdog in the child gets its chance first.
double HardTimeout(const Campaign& campaign);

class EpisodeProcess {
 public:
  EpisodeProcess(const Campaign& campaign, IsolationOptions options);
  ~EpisodeProcess();
  EpisodeProcess(const EpisodeProcess&) = delete;
  EpisodeProcess& operator=(const EpisodeProcess&) = delete;

  /// Runs one request in the child. Returns the episode's row (a crash or a hard timeout is a
  /// row), or nothing when `stop` was set and the episode did not finish within the grace.
  /// Throws what the episode threw in the child (an engine error, not a plant's numerical
  /// trouble, which is the row's status) as a std::runtime_error with its message.
  std::optional<EpisodeResult> Run(const EpisodeRequest& request, const std::atomic<bool>* stop);

  /// Starts the child now (Run starts one when none is running).
  void Start();
  /// The child's pid, or -1 when none is running (for tests).
  pid_t pid() const { return pid_; }

 private:
  /// Kills (SIGKILL) and reaps the child; returns its wait status.
  int Kill();

  const Campaign& campaign_;
  IsolationOptions options_;
  pid_t pid_{-1};
  int fd_{-1};
};

}  // namespace gaitproof
