#include "store/folder_lock.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/error.h"

namespace gaitproof {

namespace fs = std::filesystem;

std::string LockPathFor(const std::string& db_path) {
  const fs::path p(db_path);
  const std::string name = p.filename().string();
  const std::string lock = name == "results.db" ? ".gaitproof.lock" : "." + name + ".lock";
  return (p.parent_path() / lock).string();
}

namespace {

struct flock WholeFile(short type) {
  struct flock fl {};
  fl.l_type = type;
  fl.l_whence = SEEK_SET;
  fl.l_start = 0;
  fl.l_len = 0;
  return fl;
}

std::string FolderOf(const std::string& db_path) {
  const fs::path parent = fs::path(db_path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

/// The pid recorded in the lock file (what its holder wrote), or 0.
long RecordedPid(int fd) {
  char buf[32] = {};
  const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
  return n > 0 ? std::strtol(buf, nullptr, 10) : 0;
}

}  // namespace

FolderLock FolderLock::Acquire(const std::string& db_path) {
  const std::string path = LockPathFor(db_path);
  for (int attempt = 0;; ++attempt) {
    const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw RuntimeFailure(path + ": cannot open the lock file of the output folder: " + std::strerror(errno));
    struct flock fl = WholeFile(F_WRLCK);
    if (fcntl(fd, F_OFD_SETLK, &fl) != 0) {
      const int err = errno;
      if (err != EACCES && err != EAGAIN) {
        close(fd);
        throw RuntimeFailure(path + ": cannot lock the output folder: " + std::strerror(err));
      }
      // The holder writes its pid right after it takes the lock: give it a moment.
      long pid = RecordedPid(fd);
      for (int i = 0; i < 50 && pid <= 0; ++i) {
        usleep(2000);
        pid = RecordedPid(fd);
      }
      close(fd);
      throw InputError(FolderOf(db_path) + ": another gaitproof process (pid " +
                       (pid > 0 ? std::to_string(pid) : std::string("unknown")) + ") is writing " +
                       fs::path(db_path).filename().string() + " in this folder (lock " + path +
                       "); wait for it to finish or choose another --out");
    }
    // The file may have been removed (by a holder that released it) between open and lock:
    // then this lock guards nothing, and the file at `path` is taken afresh.
    struct stat held {}, now {};
    if (fstat(fd, &held) == 0 && stat(path.c_str(), &now) == 0 && held.st_dev == now.st_dev &&
        held.st_ino == now.st_ino) {
      const std::string pid = std::to_string(getpid()) + "\n";
      if (ftruncate(fd, 0) != 0 || pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
        // The lock holds without the pid in the file (a reader then names no pid).
      }
      return FolderLock(fd, path);
    }
    close(fd);
    if (attempt == 100) throw RuntimeFailure(path + ": the lock file keeps disappearing");
  }
}

FolderLock::FolderLock(FolderLock&& other) noexcept : fd_(other.fd_), path_(std::move(other.path_)) {
  other.fd_ = -1;
}

FolderLock& FolderLock::operator=(FolderLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) close(fd_);
    fd_ = other.fd_;
    path_ = std::move(other.path_);
    other.fd_ = -1;
  }
  return *this;
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) close(fd_);  // closing the descriptor releases the lock
}

void FolderLock::ReleaseAndRemove() {
  if (fd_ < 0) return;
  // Unlinked while still held, so that no other process can take the lock of a file that is
  // about to disappear and believe it owns the folder.
  unlink(path_.c_str());
  close(fd_);
  fd_ = -1;
}

std::optional<pid_t> WriterOf(const std::string& db_path) {
  const std::string path = LockPathFor(db_path);
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  struct flock who = WholeFile(F_WRLCK);
  const int rc = fcntl(fd, F_OFD_GETLK, &who);
  const long pid = rc == 0 && who.l_type != F_UNLCK ? RecordedPid(fd) : -1;
  close(fd);
  if (pid < 0) return std::nullopt;
  return static_cast<pid_t>(pid);
}

}  // namespace gaitproof
