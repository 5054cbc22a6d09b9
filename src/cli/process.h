#pragma once
/// What the command line knows about the process it runs in: the stop flag that SIGINT and
/// SIGTERM set (a run or a search finishes the episodes in flight, commits them and exits 130),
/// and the MPI job it may be one process of (read from the launcher's environment, so that a
/// build without MPI can refuse such a launch).
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace gaitproof::cli {

/// Set by SIGINT/SIGTERM once InstallStopHandlers has run; a second signal kills at once.
std::atomic<bool>& StopFlag();
void InstallStopHandlers();

/// Bounds the time from a stop signal to the end of the process, whatever the work in flight
/// is doing. After SIGINT/SIGTERM a run or a search normally ends within a batch; work that
/// never returns (a plant stuck inside one step, a bootstrap inside a library) does not, so
/// kStopBoundS after the signal this object's thread ends the process with exit 130. What was
/// committed stays committed (a batch is one transaction) and `--resume` continues.
class StopWatchdog {
 public:
  static constexpr double kStopBoundS = 10.0;
  StopWatchdog();
  ~StopWatchdog();
  StopWatchdog(const StopWatchdog&) = delete;
  StopWatchdog& operator=(const StopWatchdog&) = delete;

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  bool done_{false};
  std::thread thread_;
};

/// The number of processes of the MPI job this process belongs to (1 outside one).
int MpiWorldSizeFromEnv();
/// This process's rank in it (0 outside one).
int MpiRankFromEnv();
/// The number of the job's processes on this machine.
int LocalProcessesFromEnv();

}  // namespace gaitproof::cli
