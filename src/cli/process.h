#pragma once
/// What the command line knows about the process it runs in: the stop flag that SIGINT and
/// SIGTERM set (a run or a search finishes the episodes in flight, commits them and exits 130),
/// and the MPI job it may be one process of (read from the launcher's environment, so that a
/// build without MPI can refuse such a launch).
#include <atomic>

namespace gaitproof::cli {

/// Set by SIGINT/SIGTERM once InstallStopHandlers has run; a second signal kills at once.
std::atomic<bool>& StopFlag();
void InstallStopHandlers();

/// The number of processes of the MPI job this process belongs to (1 outside one).
int MpiWorldSizeFromEnv();
/// This process's rank in it (0 outside one).
int MpiRankFromEnv();
/// The number of the job's processes on this machine.
int LocalProcessesFromEnv();

}  // namespace gaitproof::cli
