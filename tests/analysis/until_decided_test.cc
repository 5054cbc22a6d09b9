// certify --until-decided: the looks decide on the prefix 0..n-1 of the sampled episodes, the
// database holds exactly that prefix, the decision and its look do not depend on the thread
// count, and a stopped run resumes to the same certificate.
#include <catch2/catch.hpp>

#include <atomic>
#include <filesystem>

#include "analysis/until_decided.h"
#include "engine/engine_test_util.h"  // ScratchDir
#include "store/store.h"

using namespace gaitproof;
using gaitproof::testing::ScratchDir;

namespace {

Campaign Smoke() { return LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml"); }

UntilDecidedOptions Options(const std::string& dir, int threads) {
  UntilDecidedOptions o;
  o.look_episodes = 20;
  o.max_episodes = 200;
  o.run.threads = threads;
  o.run.out_dir = dir;
  o.run.progress = false;
  return o;
}

}  // namespace

TEST_CASE("until-decided looks at the prefix of sampled episodes and stores exactly it") {
  const std::string dir = ScratchDir("until_decided_1").string();
  const Campaign c = Smoke();
  const UntilDecidedResult r = RunUntilDecided(c, Options(dir, 2));
  REQUIRE(!r.looks.empty());
  CHECK(r.episodes == r.looks.back());
  CHECK(r.episodes % 20 == 0);
  auto store = ResultStore::Open(dir + "/results.db", true);
  const auto idx = store->Indices();
  REQUIRE(static_cast<std::int64_t>(idx.size()) == r.episodes);
  for (std::size_t i = 0; i < idx.size(); ++i) CHECK(idx[i] == static_cast<std::int64_t>(i));
  // Each requirement's count is the failures among the stored rows; each decision its own
  // sequence's at the look where it came.
  for (std::size_t j = 0; j < r.requirements.size(); ++j) {
    const RequirementDecision& d = r.requirements[j];
    std::int64_t k = 0;
    store->ForEach([&](const EpisodeResult& row) {
      bool failed = true;
      for (const Verdict& v : row.verdicts)
        if (v.requirement_id == d.id) failed = !v.passed;
      k += failed;
    });
    CHECK(d.k == k);
    CHECK(d.n == r.episodes);
    std::vector<int> failed_at;  // by index
    store->ForEach([&](const EpisodeResult& row) {
      bool failed = true;
      for (const Verdict& v : row.verdicts)
        if (v.requirement_id == d.id) failed = !v.passed;
      failed_at.push_back(failed);
    });
    stats::SequentialDecision replay(d.allowed, r.alpha);
    for (std::int64_t n : r.looks) {
      std::int64_t kn = 0;
      for (std::int64_t i = 0; i < n; ++i) kn += failed_at[static_cast<std::size_t>(i)];
      replay.Look(kn, n);
    }
    CHECK(replay.decision() == d.decision);
    CHECK(replay.decided_at_n() == d.decided_at);
  }
  // smoke_lipm falls in about one episode in six: FALL-01 (allowed 1e-3) is shown to fail.
  CHECK(r.decision == stats::Decision::kFails);
  CHECK(UntilDecidedExitCode(r) == 1);

  const std::string dir1 = ScratchDir("until_decided_threads").string();
  const UntilDecidedResult one = RunUntilDecided(c, Options(dir1, 1));
  CHECK(one.looks == r.looks);
  for (std::size_t j = 0; j < r.requirements.size(); ++j) {
    CHECK(one.requirements[j].k == r.requirements[j].k);
    CHECK(one.requirements[j].decided_at == r.requirements[j].decided_at);
  }
}

TEST_CASE("until-decided stopped by its stop flag resumes to the uninterrupted certificate") {
  const Campaign c = Smoke();
  const std::string whole = ScratchDir("until_decided_whole").string();
  const UntilDecidedResult full = RunUntilDecided(c, Options(whole, 2));
  const std::string cut = ScratchDir("until_decided_cut").string();
  std::atomic<bool> stop{true};
  UntilDecidedOptions o = Options(cut, 2);
  o.run.stop = &stop;
  const UntilDecidedResult stopped = RunUntilDecided(c, o);
  CHECK(stopped.interrupted);
  stop = false;
  o.run.resume = true;
  const UntilDecidedResult resumed = RunUntilDecided(c, o);
  CHECK(!resumed.interrupted);
  CHECK(resumed.looks == full.looks);
  CHECK(CertificateJson(c, o, resumed)["requirements"] == CertificateJson(c, Options(whole, 2), full)["requirements"]);
}

TEST_CASE("until-decided refuses what it cannot decide on") {
  Campaign c = Smoke();
  UntilDecidedOptions o = Options(ScratchDir("until_decided_bad").string(), 1);
  o.max_episodes = 10;
  CHECK_THROWS_AS(RunUntilDecided(c, o), InputError);  // fewer than one look
  o = Options(ScratchDir("until_decided_bad2").string(), 1);
  c.requirements.set.requirements[0].max_failure_probability = 1.0;
  CHECK_THROWS_AS(RunUntilDecided(c, o), InputError);
}
