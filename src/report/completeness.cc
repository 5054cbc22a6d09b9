#include "report/completeness.h"

#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "store/folder_lock.h"
#include "store/store.h"

namespace gaitproof {

void CheckCompleteness(const std::string& db_path, const CompletenessPolicy& policy, std::ostream& out) {
  auto warn = [&](const std::string& what) {
    const std::string line = "WARNING: " + what + " (--allow-incomplete): the results below are NOT those of a complete run";
    out << line << "\n";
    std::fprintf(stderr, "%s\n", line.c_str());
  };
  const auto store = ResultStore::Open(db_path, true);
  const Manifest m = store->ReadManifest();
  const std::int64_t stored = store->Count();
  std::int64_t expected = m.episodes;
  if (const auto shard = store->GetInfo("shard"))
    if (shard->is_object() && (*shard)["k"].is_number_integer() && (*shard)["n"].is_number_integer()) {
      const std::int64_t k = (*shard)["k"].get<std::int64_t>(), n = (*shard)["n"].get<std::int64_t>();
      if (n >= 1 && k >= 0) expected = m.episodes > k ? (m.episodes - k + n - 1) / n : 0;
    }
  const std::string counts = std::to_string(stored) + " of " + std::to_string(expected) + " episodes stored";
  const std::filesystem::path parent = std::filesystem::path(db_path).parent_path();
  const std::string dir = parent.empty() ? std::string(".") : parent.string();

  if (const auto writer = WriterOf(db_path)) {
    const std::string who = *writer > 0 ? "pid " + std::to_string(*writer) : std::string("another process");
    if (!policy.allow_incomplete)
      throw InputError(db_path + ": a run (" + who + ") is still writing this database (" + counts +
                       " so far); " + policy.command + " refuses it: wait for the run to finish, or pass --allow-incomplete");
    warn(db_path + " is still being written by " + who + ", " + counts);
    return;
  }
  if (store->Kind() != "sampled" || store->IsComplete() || stored >= expected || !policy.refuse_incomplete) return;
  if (!policy.allow_incomplete)
    throw InputError(db_path + ": an incomplete run: " + counts + " (the run was killed or interrupted); " +
                     policy.command + " refuses it: continue the run with `gaitproof run CAMPAIGN.yaml --out " + dir +
                     " --resume` (the campaign file it was started from), or pass --allow-incomplete");
  warn(db_path + " is an INCOMPLETE run, " + counts);
}

}  // namespace gaitproof
