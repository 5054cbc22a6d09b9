// Resume, shards and merge, interruption, progress: the export never depends on how a
// campaign was split, stopped or continued.
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>

#include "engine/campaign.h"
#include "engine/engine_test_util.h"
#include "engine/runner.h"
#include "store/store.h"

using namespace gaitproof;
using gaitproof::testing::ScratchDir;

namespace {

std::string Export(const std::string& db) { return gaitproof::testing::ExportText(db); }

Campaign Smoke() { return LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml"); }

RunOptions Options(const std::string& db, int threads) {
  RunOptions o;
  o.db_path = db;
  o.threads = threads;
  o.progress = false;
  return o;
}

}  // namespace

TEST_CASE("Shards merged give the export of one run, each shard holds its strided indices") {
  const auto dir = ScratchDir("shards");
  const Campaign c = Smoke();
  const std::string whole = (dir / "whole.db").string();
  RunCampaign(c, Options(whole, 1));
  std::vector<std::string> shards;
  for (std::int64_t k = 0; k < 3; ++k) {
    RunOptions o = Options((dir / ("s" + std::to_string(k) + ".db")).string(), 2);
    o.shard = {k, 3};
    const RunSummary s = RunCampaign(c, o);
    CHECK(s.complete);
    CHECK(s.expected == 8);
    auto store = ResultStore::Open(o.db_path, true);
    for (auto i : store->Indices()) CHECK(i % 3 == k);
    CHECK((*store->GetInfo("shard"))["n"] == 3);
    shards.push_back(o.db_path);
  }
  const std::string merged = (dir / "merged.db").string();
  ResultStore::Merge(merged, shards);
  CHECK(Export(merged) == Export(whole));
  CHECK_THROWS_AS(ResultStore::Merge((dir / "m2.db").string(), {shards[0], shards[2]}), InputError);
  CHECK(ShardSpec{1, 3}.Size(24) == 8);
  CHECK(ShardSpec{2, 5}.Size(3) == 1);
  CHECK(ShardSpec{3, 5}.Size(3) == 0);
  CHECK(ShardSpec::Parse("2/5", "x").k == 2);
  CHECK_THROWS_AS(ShardSpec::Parse("5/5", "x"), InputError);
  CHECK_THROWS_AS(ShardSpec::Parse("1", "x"), InputError);
  CHECK_THROWS_AS(ShardSpec::Parse("a/2", "x"), InputError);
  CHECK_THROWS_AS(ShardSpec::Parse("-1/2", "x"), InputError);
}

TEST_CASE("Resume fills exactly the missing episodes, whatever the holes") {
  const auto dir = ScratchDir("resume");
  const Campaign c = Smoke();
  const std::string whole = (dir / "whole.db").string();
  RunCampaign(c, Options(whole, 2));
  // A partial database as a kill would leave it: some batches committed, in any order.
  const std::string partial = (dir / "partial.db").string();
  {
    auto src = ResultStore::Open(whole, true);
    auto dst = ResultStore::Create(partial, src->ReadManifest());
    std::vector<EpisodeResult> some;
    for (std::int64_t i : {0, 1, 2, 3, 9, 17, 23}) some.push_back(src->Read(i));
    dst->Write(some);
    CHECK_FALSE(dst->IsComplete());
  }
  RunOptions o = Options(partial, 2);
  CHECK_THROWS_WITH(RunCampaign(c, o), Catch::Contains("already exists"));  // needs resume
  o.resume = true;
  const RunSummary s = RunCampaign(c, o);
  CHECK(s.ran == 24 - 7);
  CHECK(s.episodes == 24);
  CHECK(s.complete);
  CHECK(Export(partial) == Export(whole));
  CHECK(ResultStore::Open(partial, true)->IsComplete());
  // Resuming a complete run runs nothing.
  CHECK(RunCampaign(c, o).ran == 0);
  // Resume without a database starts one.
  RunOptions fresh = Options((dir / "fresh.db").string(), 1);
  fresh.resume = true;
  CHECK(RunCampaign(c, fresh).ran == 24);
  CHECK(Export(fresh.db_path) == Export(whole));
}

TEST_CASE("Resume refuses another campaign (naming both hashes) and another shard") {
  const auto dir = ScratchDir("resume_refuse");
  const Campaign c = Smoke();
  RunOptions o = Options((dir / "r.db").string(), 1);
  o.shard = {0, 4};
  RunCampaign(c, o);
  Campaign other = c;
  other.seed = 8;
  o.resume = true;
  try {
    RunCampaign(other, o);
    FAIL("resumed another campaign");
  } catch (const InputError& e) {
    const std::string msg = e.what();
    CHECK(msg.find(ConfigHash(c)) != std::string::npos);
    CHECK(msg.find(ConfigHash(other)) != std::string::npos);
  }
  o.shard = {1, 4};
  CHECK_THROWS_WITH(RunCampaign(c, o), Catch::Contains("shard"));
  o.shard = {};
  CHECK_THROWS_WITH(RunCampaign(c, o), Catch::Contains("whole campaign"));
}

TEST_CASE("A stop request finishes what is in flight, commits it, and leaves a resumable run") {
  const auto dir = ScratchDir("stop");
  const Campaign c = Smoke();
  std::atomic<bool> stop{true};
  RunOptions o = Options((dir / "r.db").string(), 2);
  o.stop = &stop;
  const RunSummary s = RunCampaign(c, o);
  CHECK(s.interrupted);
  CHECK_FALSE(s.complete);
  CHECK(s.ran == 0);
  CHECK_FALSE(ResultStore::Open(o.db_path, true)->IsComplete());
  stop = false;
  o.resume = true;
  const RunSummary t = RunCampaign(c, o);
  CHECK(t.complete);
  CHECK_FALSE(t.interrupted);
  const std::string whole = (dir / "whole.db").string();
  RunCampaign(c, Options(whole, 1));
  CHECK(Export(o.db_path) == Export(whole));
}

TEST_CASE("Progress: a plain line every 10 % off a terminal, a live line on one") {
  auto capture = [](std::int64_t total, std::int64_t already, bool tty) {
    std::FILE* f = std::tmpfile();
    REQUIRE(f != nullptr);
    {
      Progress p(total, already, true, f, tty);
      for (std::int64_t d = already + 1; d <= total; ++d) p.Update(d, d / 4);
    }
    std::rewind(f);
    std::string out;
    char buf[512];
    while (std::fgets(buf, sizeof buf, f)) out += buf;
    std::fclose(f);
    return out;
  };
  const std::string plain = capture(40, 0, false);
  INFO(plain);
  std::size_t lines = 0;
  for (char ch : plain) lines += ch == '\n';
  CHECK(lines == 10);
  CHECK(plain.find("4/40 episodes (10%)") != std::string::npos);
  CHECK(plain.find("40/40 episodes (100%)") != std::string::npos);
  CHECK(plain.find("falls 10") != std::string::npos);
  CHECK(plain.find("ETA") != std::string::npos);
  CHECK(plain.find('\r') == std::string::npos);
  // A resumed run counts from what is stored and prints only the remaining steps.
  const std::string resumed = capture(40, 20, false);
  lines = 0;
  for (char ch : resumed) lines += ch == '\n';
  CHECK(lines == 5);
  CHECK(resumed.find("24/40 episodes (60%)") != std::string::npos);
  const std::string live = capture(40, 0, true);
  CHECK(live.find('\r') != std::string::npos);
  CHECK(live.find("40/40 episodes") != std::string::npos);
  CHECK(live.find("falls 10") != std::string::npos);
  // Disabled: silent.
  std::FILE* f = std::tmpfile();
  Progress off(10, 0, false, f, false);
  off.Update(10, 0);
  CHECK(std::ftell(f) == 0);
  std::fclose(f);
}

TEST_CASE("The manifest records where the results came from") {
  const auto dir = ScratchDir("provenance");
  const Campaign c = Smoke();
  RunOptions o = Options((dir / "r.db").string(), 1);
  o.extra_provenance = {{"cli11", "x.y"}};
  RunCampaign(c, o);
  const Manifest m = ResultStore::Open(o.db_path, true)->ReadManifest();
  for (const char* key : {"code_version", "compiler", "build_type", "cxx_flags", "eigen", "sundials", "yaml_cpp",
                          "sqlite", "boost", "nlohmann_json", "simbody", "urdfdom", "plants", "random_generator"}) {
    INFO(key);
    CHECK(m.provenance.contains(key));
  }
  CHECK(m.provenance["cli11"] == "x.y");
  CHECK(m.provenance["sqlite"]["runtime"].get<std::string>().rfind("3.", 0) == 0);
  CHECK(m.provenance["sundials"].get<std::string>().rfind("6.", 0) == 0);
  CHECK(m.provenance["random_generator"].get<std::string>().find("Philox") != std::string::npos);
  // The fully resolved campaign (defaults included) and its hash.
  CHECK(m.config == ResolvedJson(c));
  CHECK(m.config_hash == ConfigHash(c));
  CHECK(m.config["controller"].contains("period_s"));
  CHECK(m.config["lipm"].is_object());
}
