#include "cli/process.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>

namespace gaitproof::cli {

namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void OnStopSignal(int) {
  g_stop.store(true);
  const char msg[] = "\ngaitproof: stopping: finishing the episodes in flight (signal again to kill)\n";
  const ssize_t ignored = write(STDERR_FILENO, msg, sizeof msg - 1);
  (void)ignored;
}

}  // namespace

std::atomic<bool>& StopFlag() { return g_stop; }

void InstallStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

StopWatchdog::StopWatchdog()
    : thread_([this] {
        std::unique_lock<std::mutex> lock(mu_);
        while (!done_ && !StopFlag().load()) cv_.wait_for(lock, std::chrono::milliseconds(100));
        if (done_) return;
        if (cv_.wait_for(lock, std::chrono::duration<double>(kStopBoundS), [this] { return done_; })) return;
        const char msg[] =
            "gaitproof: the episodes in flight did not finish within 10 s of the stop signal: exiting now "
            "(committed episodes are kept; continue with --resume)\n";
        const ssize_t ignored = write(STDERR_FILENO, msg, sizeof msg - 1);
        (void)ignored;
        _exit(130);
      }) {}

StopWatchdog::~StopWatchdog() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    done_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

int MpiWorldSizeFromEnv() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(var)) return std::max(1, std::atoi(v));
  return 1;
}

int MpiRankFromEnv() {
  for (const char* var : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"})
    if (const char* v = std::getenv(var)) return std::atoi(v);
  return 0;
}

int LocalProcessesFromEnv() {
  if (const char* v = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE")) return std::max(1, std::atoi(v));
  return MpiWorldSizeFromEnv();
}

}  // namespace gaitproof::cli
