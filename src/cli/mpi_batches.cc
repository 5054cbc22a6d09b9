#include "cli/mpi_batches.h"

#include <mpi.h>
#include <unistd.h>

#include <cmath>
#include <memory>

#include "core/error.h"
#include "engine/pool.h"
#include "store/result.h"

namespace gaitproof::cli {

namespace {

constexpr int kTagWork = 11;
constexpr int kTagResult = 12;

/// Waits for a request to complete, sleeping between tests (MPI's blocking calls poll a core).
void Wait(MPI_Request* r) {
  int done = 0;
  for (;;) {
    MPI_Test(r, &done, MPI_STATUS_IGNORE);
    if (done) return;
    usleep(500);
  }
}

void Send(const std::string& text, int to, int tag) {
  MPI_Request r;
  MPI_Isend(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD, &r);
  Wait(&r);
}

std::string Receive(int from, int tag) {
  int flag = 0;
  MPI_Status st;
  for (;;) {
    MPI_Iprobe(from, tag, MPI_COMM_WORLD, &flag, &st);
    if (flag) break;
    usleep(500);
  }
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  std::string text(static_cast<std::size_t>(n), '\0');
  MPI_Recv(text.data(), n, MPI_CHAR, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return text;
}

}  // namespace

MpiBatches::MpiBatches() { MPI_Comm_size(MPI_COMM_WORLD, &size_); }

MpiBatches::~MpiBatches() {
  if (!finished_) Finish(3);
}

std::vector<EpisodeResult> MpiBatches::Run(const Campaign& campaign, const std::vector<EpisodeRequest>& requests,
                                           const BatchRunner& local) {
  const std::string hash = ConfigHash(campaign);
  if (hash != campaign_hash_) {
    const std::string msg = nlohmann::json{{"campaign", ResolvedJson(campaign)}}.dump();
    for (int r = 1; r < size_; ++r) Send(msg, r, kTagWork);
    campaign_hash_ = hash;
  }
  const auto R = static_cast<std::size_t>(size_);
  // Every rank's share is sent before rank 0 runs its own.
  std::vector<std::string> msgs(R);
  std::vector<MPI_Request> sends(R);
  for (std::size_t r = 1; r < R; ++r) {
    nlohmann::json batch = nlohmann::json::array();
    for (std::size_t p = r; p < requests.size(); p += R)
      batch.push_back({{"index", requests[p].index},
                       {"scenario", requests[p].scenario ? ScenarioToJson(*requests[p].scenario) : nlohmann::json(nullptr)},
                       {"origin", requests[p].origin}});
    msgs[r] = nlohmann::json{{"batch", batch}}.dump();
    MPI_Isend(msgs[r].data(), static_cast<int>(msgs[r].size()), MPI_CHAR, static_cast<int>(r), kTagWork, MPI_COMM_WORLD,
              &sends[r]);
  }
  std::vector<EpisodeRequest> mine;
  for (std::size_t p = 0; p < requests.size(); p += R) mine.push_back(requests[p]);
  std::vector<EpisodeResult> out(requests.size());
  {
    std::vector<EpisodeResult> own = local(mine);
    for (std::size_t k = 0; k < own.size(); ++k) out[k * R] = std::move(own[k]);
  }
  for (std::size_t r = 1; r < R; ++r) {
    Wait(&sends[r]);
    const nlohmann::json reply = nlohmann::json::parse(Receive(static_cast<int>(r), kTagResult));
    if (reply.contains("error"))
      throw RuntimeFailure("MPI rank " + std::to_string(r) + ": " + reply["error"].get<std::string>());
    const auto& rs = reply.at("results");
    std::size_t k = 0;
    for (std::size_t p = r; p < requests.size(); p += R, ++k) out[p] = ResultFromWire(rs.at(k));
    if (k != rs.size()) throw RuntimeFailure("MPI rank " + std::to_string(r) + ": sent " + std::to_string(rs.size()) + " results for " + std::to_string(k) + " requests");
  }
  return out;
}

void MpiBatches::Finish(int exit_code) {
  if (finished_) return;
  finished_ = true;
  const std::string msg = nlohmann::json{{"finish", exit_code}}.dump();
  for (int r = 1; r < size_; ++r) Send(msg, r, kTagWork);
}

int MpiBatchWorker(int threads) {
  std::unique_ptr<Campaign> campaign;
  std::unique_ptr<EpisodePool> pool;
  for (;;) {
    const nlohmann::json msg = nlohmann::json::parse(Receive(0, kTagWork));
    if (msg.contains("finish")) return msg["finish"].get<int>();
    if (msg.contains("campaign")) {
      pool.reset();
      campaign = std::make_unique<Campaign>(LoadResolvedCampaign(msg["campaign"], "campaign sent by MPI rank 0"));
      pool = std::make_unique<EpisodePool>(*campaign, threads);
      continue;
    }
    nlohmann::json reply;
    try {
      if (!pool) throw RuntimeFailure("a batch before the campaign");
      std::vector<EpisodeRequest> reqs;
      for (const auto& q : msg.at("batch")) {
        EpisodeRequest r;
        r.index = q.at("index").get<std::int64_t>();
        if (!q.at("scenario").is_null()) r.scenario = ScenarioFromJson(q["scenario"], "scenario sent by MPI rank 0");
        r.origin = q.at("origin");
        reqs.push_back(std::move(r));
      }
      nlohmann::json rs = nlohmann::json::array();
      for (const EpisodeResult& r : pool->RunBatch(reqs)) rs.push_back(ResultToWire(r));
      reply = {{"results", std::move(rs)}};
    } catch (const std::exception& e) {
      reply = {{"error", e.what()}};
    }
    Send(reply.dump(), 0, kTagResult);
  }
}

}  // namespace gaitproof::cli
