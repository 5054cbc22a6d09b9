// Shard databases, merge and its refusals, run_info, totals, atomic creation.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "store/record_codec.h"
#include "core/error.h"
#include "store/store.h"

using namespace gaitproof;
namespace fs = std::filesystem;

namespace {

fs::path Dir(const std::string& name) {
  const auto dir = fs::temp_directory_path() / "gaitproof_merge_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

Manifest MakeManifest(const std::string& hash, std::int64_t episodes) {
  Manifest m;
  m.campaign_name = "unit";
  m.config = {{"name", "unit"}};
  m.config_hash = hash;
  m.code_version = "test";
  m.episodes = episodes;
  m.seed = 3;
  m.created_utc = "2025-01-01T00:00:00Z";
  return m;
}

EpisodeResult Result(std::int64_t i) {
  EpisodeResult r;
  r.index = i;
  r.seed = 3;
  r.fell = i % 3 == 0;
  r.status = i == 4 ? EpisodeStatus::kTimeout : EpisodeStatus::kOk;
  FaultRecord f0;
  f0.fault = 0;
  f0.present = true;
  if (i % 2) f0.t_active_s = 1.5;
  f0.max_abs_effect = 0.1 * static_cast<double>(i);
  FaultRecord f1;
  f1.fault = 1;
  r.params.faults = {f0, f1};
  Verdict a;
  a.requirement_id = "B-02";  // requirement order is not alphabetical: merge must keep it
  a.monitor = "fall";
  Verdict b = a;
  b.requirement_id = "A-01";
  r.verdicts = {a, b};
  return r;
}

/// A shard database holding `indices`.
std::string Shard(const fs::path& dir, const std::string& name, const std::string& hash,
                  const std::vector<std::int64_t>& indices, std::int64_t n = 6) {
  const std::string path = (dir / name).string();
  auto s = ResultStore::Create(path, MakeManifest(hash, n));
  std::vector<EpisodeResult> rs;
  for (auto i : indices) rs.push_back(Result(i));
  s->Write(rs);
  return path;
}

std::string Export(const std::string& db) {
  std::string out;
  ResultStore::Open(db, true)->ForEach([&](const EpisodeResult& r) { out += ResultToJson(r).dump() + "\n"; });
  return out;
}

}  // namespace

TEST_CASE("Merge joins shards into the database an unsharded run would have written") {
  const auto dir = Dir("ok");
  const std::string whole = Shard(dir, "whole.db", "h1", {0, 1, 2, 3, 4, 5});
  const std::string a = Shard(dir, "a.db", "h1", {0, 2, 4});
  const std::string b = Shard(dir, "b.db", "h1", {5, 1, 3});
  const std::string out = (dir / "merged.db").string();
  bool finished = false;
  ResultStore::Merge(out, {a, b}, [&](ResultStore& s) {
    finished = true;
    s.SetInfo("note", {{"x", 1}});
  });
  CHECK(finished);
  CHECK(Export(out) == Export(whole));
  auto m = ResultStore::Open(out, true);
  CHECK(m->IsComplete());
  CHECK(m->ReadManifest().config_hash == "h1");
  REQUIRE(m->GetInfo("merged_from"));
  CHECK(m->GetInfo("merged_from")->size() == 2);
  CHECK((*m->GetInfo("note"))["x"] == 1);
  CHECK(m->Read(2).verdicts[0].requirement_id == "B-02");
  const StoreTotals t = m->Totals();
  CHECK(t.episodes == 6);
  CHECK(t.falls == 2);
  CHECK(t.timeouts == 1);
  CHECK(t.not_ok == 1);
  const auto tallies = m->FaultTallies();
  REQUIRE(tallies.size() == 2);
  CHECK(tallies[0].present == 6);
  CHECK(tallies[0].effective == 3);
  CHECK(tallies[0].max_abs_effect == Approx(0.5));
  CHECK(tallies[1].present == 0);
  CHECK(tallies[1].effective == 0);
  // Merging again onto the same output is refused.
  CHECK_THROWS_AS(ResultStore::Merge(out, {a, b}), InputError);
}

TEST_CASE("Merge refuses a missing shard, a doubled shard and a foreign config hash, writing nothing") {
  const auto dir = Dir("refuse");
  const std::string a = Shard(dir, "a.db", "h1", {0, 2, 4});
  const std::string b = Shard(dir, "b.db", "h1", {1, 3, 5});
  const std::string partial = Shard(dir, "partial.db", "h1", {1, 5});
  const std::string foreign = Shard(dir, "foreign.db", "h2", {1, 3, 5});
  const std::string longer = Shard(dir, "longer.db", "h1", {1, 3, 5}, 8);
  const std::string out = (dir / "out.db").string();
  auto refused = [&](const std::vector<std::string>& shards, const std::vector<std::string>& words) {
    try {
      ResultStore::Merge(out, shards);
      FAIL("merge accepted");
    } catch (const InputError& e) {
      const std::string msg = e.what();
      INFO(msg);
      for (const auto& w : words) CHECK(msg.find(w) != std::string::npos);
    }
    CHECK_FALSE(fs::exists(out));
    CHECK_FALSE(fs::exists(out + ".part"));
    CHECK_FALSE(fs::exists(out + ".part.db"));
  };
  refused({a}, {"3 of 6 episodes missing", "indices 1, 3, 5"});
  refused({a, partial}, {"1 of 6 episodes missing", "indices 3"});
  refused({a, b, b}, {"present more than once", "index 1 in " + b + " " + b});
  refused({a, b, partial}, {"2 episodes present more than once", "index 1", "index 5"});
  refused({a, foreign}, {"config hash h2", "h1", foreign});
  refused({a, longer}, {"8 episodes"});
  CHECK_THROWS_AS(ResultStore::Merge(out, {}), InputError);
  CHECK_THROWS_AS(ResultStore::Merge(out, {(dir / "absent.db").string()}), InputError);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("Creation is atomic and run_info round-trips") {
  const auto dir = Dir("create");
  const std::string path = (dir / "r.db").string();
  // A creation killed half-way leaves only its own .part-<pid> file, which no later creation
  // shares; this one's temporary file is gone once the database exists.
  { std::ofstream(path + ".part-1") << "half-written"; }
  auto s = ResultStore::Create(path, MakeManifest("h", 2), {{"shard", {{"k", 1}, {"n", 3}}}});
  for (const auto& e : fs::directory_iterator(dir))
    CHECK(e.path().filename().string().find(".part-" + std::to_string(getpid())) == std::string::npos);
  CHECK(fs::exists(path + ".part-1"));
  CHECK((*s->GetInfo("shard"))["n"] == 3);
  CHECK_FALSE(s->GetInfo("absent"));
  s->SetInfo("shard", {{"k", 2}, {"n", 3}});
  CHECK((*s->GetInfo("shard"))["k"] == 2);
  // An index is stored once: writing it again fails and leaves the batch out.
  s->Write({Result(0)});
  CHECK_THROWS(s->Write({Result(1), Result(0)}));
  CHECK(s->Count() == 1);
  CHECK_THROWS_AS(ResultStore::Create(path, MakeManifest("h", 2)), InputError);
}
