#pragma once
/// One writer per results database, enforced by the operating system.
///
/// A run holds an exclusive open-file-description lock (fcntl F_OFD_SETLK: released only when
/// its own descriptor closes, never by another descriptor of the same file) on a lock file beside its
/// database for its whole life: `DIR/.gaitproof.lock` for `DIR/results.db`,
/// `DIR/.<name>.lock` for another database (a shard's, so that the shards of a job array can
/// share one folder). The holder's pid is written into the file. The kernel drops the lock when
/// the process ends, however it ends (SIGKILL included), so a stale file never blocks a run.
///
/// Readers (report, export, status, replay) never take the lock: WriterOf asks the kernel whether
/// it is held (F_OFD_GETLK), which neither blocks nor disturbs a writer.
#include <optional>
#include <string>
#include <sys/types.h>

namespace gaitproof {

/// The lock file of the database at `db_path`.
std::string LockPathFor(const std::string& db_path);

class FolderLock {
 public:
  /// Takes the lock of `db_path` without waiting; the database's folder must exist. Throws
  /// InputError naming the folder and the pid of the process that holds it, RuntimeFailure when
  /// the lock file cannot be opened.
  static FolderLock Acquire(const std::string& db_path);
  FolderLock(FolderLock&& other) noexcept;
  FolderLock& operator=(FolderLock&& other) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();
  /// Releases the lock and removes the lock file (used when a refused run leaves nothing behind).
  void ReleaseAndRemove();
  const std::string& path() const { return path_; }

 private:
  FolderLock(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  int fd_{-1};
  std::string path_;
};

/// The pid of the process holding the lock of `db_path` (as it recorded it; 0 when unreadable),
/// or nothing when no process does (no lock file, or nobody holds it). Never takes the lock.
std::optional<pid_t> WriterOf(const std::string& db_path);

}  // namespace gaitproof
