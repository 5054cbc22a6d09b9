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

namespace gaitproof {

double HardTimeout(const Campaign& campaign) {
  const double t = campaign.episode_timeout_s;
  if (!(t > 0.0)) return 0.0;
  return t + std::max(1.0, 0.5 * t);
}

// ---------------------------------------------------------------------------------------------
// Lossless result JSON.

namespace {

nlohmann::json OptionalJson(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
std::optional<double> OptionalFrom(const nlohmann::json& j) {
  if (j.is_null()) return std::nullopt;
  return j.get<double>();
}

}  // namespace

nlohmann::json ResultToFullJson(const EpisodeResult& r) {
  nlohmann::json j;
  j["index"] = r.index;
  j["seed"] = r.seed;
  j["params"] = r.params;
  j["fell"] = r.fell;
  j["t_fall_s"] = OptionalJson(r.t_fall_s);
  j["fall_reason"] = r.fall_reason;
  j["status"] = r.status;
  j["steps"] = r.steps;
  j["sim_time_s"] = r.sim_time_s;
  j["terminated_early"] = r.terminated_early;
  j["figures"] = r.figures;
  nlohmann::json vs = nlohmann::json::array();
  for (const Verdict& v : r.verdicts) {
    vs.push_back({{"id", v.requirement_id},
                  {"monitor", v.monitor},
                  {"unit", v.unit},
                  {"passed", v.passed},
                  {"worst_margin", v.worst_margin},
                  {"t_worst_s", v.t_worst_s},
                  {"first_violation_s", OptionalJson(v.first_violation_s)},
                  {"violation_duration_s", v.violation_duration_s},
                  {"undefined_duration_s", v.undefined_duration_s},
                  {"char_scale", v.char_scale},
                  {"n_samples", v.n_samples},
                  {"reason", v.reason}});
  }
  j["verdicts"] = std::move(vs);
  j["wall_time_s"] = r.wall_time_s;
  j["origin"] = r.origin;
  j["scenario"] = r.scenario;
  return j;
}

EpisodeResult ResultFromFullJson(const nlohmann::json& j) {
  EpisodeResult r;
  r.index = j.at("index").get<std::int64_t>();
  r.seed = j.at("seed").get<std::uint64_t>();
  r.params = j.at("params");
  r.fell = j.at("fell").get<bool>();
  r.t_fall_s = OptionalFrom(j.at("t_fall_s"));
  r.fall_reason = j.at("fall_reason").get<std::string>();
  r.status = j.at("status").get<std::string>();
  r.steps = j.at("steps").get<std::int64_t>();
  r.sim_time_s = j.at("sim_time_s").get<double>();
  r.terminated_early = j.at("terminated_early").get<bool>();
  r.figures = j.at("figures");
  for (const auto& o : j.at("verdicts")) {
    Verdict v;
    v.requirement_id = o.at("id").get<std::string>();
    v.monitor = o.at("monitor").get<std::string>();
    v.unit = o.at("unit").get<std::string>();
    v.passed = o.at("passed").get<bool>();
    v.worst_margin = o.at("worst_margin").get<double>();
    v.t_worst_s = o.at("t_worst_s").get<double>();
    v.first_violation_s = OptionalFrom(o.at("first_violation_s"));
    v.violation_duration_s = o.at("violation_duration_s").get<double>();
    v.undefined_duration_s = o.at("undefined_duration_s").get<double>();
    v.char_scale = o.at("char_scale").get<double>();
    v.n_samples = o.at("n_samples").get<long>();
    v.reason = o.at("reason").get<std::string>();
    r.verdicts.push_back(std::move(v));
  }
  r.wall_time_s = j.at("wall_time_s").get<double>();
  r.origin = j.at("origin");
  r.scenario = j.at("scenario");
  return r;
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
        reply = {{"result", ResultToFullJson(runner.Run(request))}};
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
  auto lost = [&](const std::string& status, const std::string& why) {
    EpisodeResult r;
    r.index = request.index;
    r.seed = campaign_.seed;
    r.status = status;
    r.origin = request.origin.is_null() ? SampledOrigin(request.index) : request.origin;
    r.scenario = request.scenario ? ScenarioToJson(*request.scenario) : nlohmann::json(nullptr);
    r.figures = {{"error", why}};
    r.wall_time_s = Now() - t0;
    return r;
  };

  if (!WriteFrame(fd_, nlohmann::json::to_cbor(j))) {
    const int status = Kill();
    return lost("crash", DescribeWaitStatus(status) + " before the episode started");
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
      return lost("timeout", "worker process killed after " + std::to_string(now - t0) +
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
    return lost("crash", DescribeWaitStatus(status) + " during the episode");
  }
  const nlohmann::json reply = nlohmann::json::from_cbor(in);
  if (reply.contains("error")) throw std::runtime_error(reply.at("error").get<std::string>());
  return ResultFromFullJson(reply.at("result"));
}

}  // namespace gaitproof
