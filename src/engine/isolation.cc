#include "engine/isolation.h"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "store/record_codec.h"

namespace gaitproof {

double HardTimeout(const Campaign& campaign) {
  const double t = campaign.episode_timeout_s;
  if (!(t > 0.0)) return 0.0;
  return t + std::max(1.0, 0.5 * t);
}

// ---------------------------------------------------------------------------------------------
// Frames: an 8-byte little-endian length, then that many bytes of CBOR.

namespace {

constexpr std::uint64_t kMaxFrame = std::uint64_t{1} << 30;

bool WriteAll(int fd, const std::uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::send(fd, p, n, MSG_NOSIGNAL);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool WriteFrame(int fd, const std::vector<std::uint8_t>& payload) {
  std::uint8_t header[8];
  std::uint64_t n = payload.size();
  for (int i = 0; i < 8; ++i) header[i] = static_cast<std::uint8_t>(n >> (8 * i));
  return WriteAll(fd, header, sizeof header) && WriteAll(fd, payload.data(), payload.size());
}

/// Blocking read of exactly n bytes; false on EOF or error.
bool ReadAll(int fd, std::uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t r = ::read(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

bool ReadFrame(int fd, std::vector<std::uint8_t>* payload) {
  std::uint8_t header[8];
  if (!ReadAll(fd, header, sizeof header)) return false;
  std::uint64_t n = 0;
  for (int i = 0; i < 8; ++i) n |= std::uint64_t{header[i]} << (8 * i);
  if (n > kMaxFrame) return false;
  payload->resize(static_cast<std::size_t>(n));
  return ReadAll(fd, payload->data(), payload->size());
}

[[noreturn]] void ChildMain(const Campaign& campaign, int fd) {
  // The parent decides when a run stops; a terminal's ^C reaches the whole process group.
  signal(SIGINT, SIG_IGN);
  signal(SIGTERM, SIG_DFL);
  signal(SIGPIPE, SIG_DFL);
  // A crash is the child's end, with its own signal: no handler of the parent's (a test
  // framework's, say) runs in its place.
  for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) signal(sig, SIG_DFL);
  try {
    EpisodeRunner runner(campaign);
    std::vector<std::uint8_t> in;
    while (ReadFrame(fd, &in)) {
      nlohmann::json reply;
      try {
        const nlohmann::json j = nlohmann::json::from_cbor(in);
        EpisodeRequest request;
        request.index = j.at("index").get<std::int64_t>();
        if (!j.at("scenario").is_null()) request.scenario = ScenarioFromJson(j.at("scenario"), "episode request");
        request.origin = j.at("origin");
        reply = {{"result", ResultToWire(runner.Run(request))}};
      } catch (const std::exception& e) {
        reply = {{"error", e.what()}};
      }
      if (!WriteFrame(fd, nlohmann::json::to_cbor(reply))) break;
    }
  } catch (...) {
    _exit(3);
  }
  _exit(0);
}

std::string DescribeWaitStatus(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = sigabbrev_np(sig);
    return "worker process killed by signal " + std::to_string(sig) + " (SIG" + (name ? name : "?") + ")";
  }
  if (WIFEXITED(status)) return "worker process exited with code " + std::to_string(WEXITSTATUS(status));
  return "worker process ended (wait status " + std::to_string(status) + ")";
}

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

EpisodeProcess::EpisodeProcess(const Campaign& campaign, IsolationOptions options)
    : campaign_(campaign), options_(options) {}

EpisodeProcess::~EpisodeProcess() {
  if (pid_ > 0) Kill();
}

void EpisodeProcess::Start() {
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
    throw std::runtime_error(std::string("isolation: socketpair: ") + std::strerror(errno));
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    ::close(sv[0]);
    ::close(sv[1]);
    throw std::runtime_error(std::string("isolation: fork: ") + std::strerror(e));
  }
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) _exit(1);
    // Keep stderr (sanitizer and diagnostic output) and the child's own socket; every other
    // descriptor (databases, locks, other workers' sockets) belongs to the parent.
    if (::dup2(sv[1], 3) < 0) _exit(1);
    ::close_range(4, ~0U, 0);
    ChildMain(campaign_, 3);
  }
  ::close(sv[1]);
  pid_ = pid;
  fd_ = sv[0];
}

int EpisodeProcess::Kill() {
  int status = 0;
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  if (fd_ >= 0) ::close(fd_);
  pid_ = -1;
  fd_ = -1;
  return status;
}

std::optional<EpisodeResult> EpisodeProcess::Run(const EpisodeRequest& request,
                                                 const std::atomic<bool>* stop) {
  if (pid_ <= 0) Start();
  const nlohmann::json j = {
      {"index", request.index},
      {"scenario", request.scenario ? ScenarioToJson(*request.scenario) : nlohmann::json(nullptr)},
      {"origin", request.origin}};
  const double t0 = Now();

  // The row of an episode whose child did not give one: what the request says, and why.
  auto lost = [&](EpisodeStatus status, const std::string& why) {
    EpisodeResult r;
    r.index = request.index;
    r.seed = campaign_.seed;
    r.status = status;
    r.origin = request.origin.is_null() ? EpisodeOrigin::Sampled(request.index)
                                        : OriginFromJson(request.origin, "episode request: origin");
    r.scenario = request.scenario ? ScenarioToJson(*request.scenario) : nlohmann::json(nullptr);
    r.figures.error = why;
    r.wall_time_s = Now() - t0;
    return r;
  };

  if (!WriteFrame(fd_, nlohmann::json::to_cbor(j))) {
    const int status = Kill();
    return lost(EpisodeStatus::kCrash, DescribeWaitStatus(status) + " before the episode started");
  }
  std::optional<double> stop_since;
  for (;;) {
    pollfd p{fd_, POLLIN, 0};
    const int n = ::poll(&p, 1, 100);
    if (n < 0 && errno != EINTR) throw std::runtime_error(std::string("isolation: poll: ") + std::strerror(errno));
    if (n > 0) break;
    const double now = Now();
    if (options_.hard_timeout_s > 0.0 && now - t0 > options_.hard_timeout_s) {
      Kill();
      return lost(EpisodeStatus::kTimeout, "worker process killed after " + std::to_string(now - t0) +
                                 " s wall (hard limit " + std::to_string(options_.hard_timeout_s) +
                                 " s: the episode did not return to the cooperative watchdog)");
    }
    if (stop && stop->load()) {
      if (!stop_since) stop_since = now;
      if (now - *stop_since > options_.stop_grace_s) {
        Kill();
        return std::nullopt;
      }
    }
  }
  std::vector<std::uint8_t> in;
  if (!ReadFrame(fd_, &in)) {
    const int status = Kill();
    return lost(EpisodeStatus::kCrash, DescribeWaitStatus(status) + " during the episode");
  }
  const nlohmann::json reply = nlohmann::json::from_cbor(in);
  if (reply.contains("error")) throw std::runtime_error(reply.at("error").get<std::string>());
  return ResultFromWire(reply.at("result"));
}

}  // namespace gaitproof
