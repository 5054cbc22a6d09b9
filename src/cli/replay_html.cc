#include "cli/replay_html.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/files.h"
#include "engine/campaign.h"
#include "engine/plants.h"
#include "engine/replay.h"
#include "engine/sweep.h"
#include "report/analysis.h"
#include "report/diff.h"
#include "report/replay_page.h"
#include "store/store.h"

namespace gaitproof {

namespace fs = std::filesystem;

namespace {

void CheckFolder(const fs::path& dir, const std::string& what) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(what + ": folder '" + dir.string() + "' does not exist");
  if (::access(dir.c_str(), W_OK) != 0) throw InputError(what + ": folder '" + dir.string() + "' is not writable");
}

/// The campaign a database stores, as the replay ran it.
Campaign StoredCampaignOf(const std::string& db_path) {
  auto store = ResultStore::Open(db_path, true);
  return LoadResolvedCampaign(store->ReadManifest().config, db_path + " (manifest)");
}

/// The URDF text of a multibody campaign's robot, empty for a plant drawn as a pendulum.
std::string UrdfOf(const Campaign& c, const std::string& db_path) {
  const nlohmann::json spec = ResolveRobotSpec(c.robot.spec, db_path + " (manifest)");
  if (c.plant != "gtx3" || !spec.contains("multibody") || !spec["multibody"].contains("urdf")) return {};
  fs::path p = spec["multibody"]["urdf"].get<std::string>();
  if (p.is_relative()) p = fs::path(RepositoryRoot()) / p;
  std::ifstream in(p, std::ios::binary);
  if (!in) throw InputError(db_path + ": robot.multibody.urdf: cannot read '" + p.string() + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Outcome(const EpisodeResult& r) {
  char buf[96];
  if (r.fell && r.t_fall_s)
    std::snprintf(buf, sizeof buf, "fell at %.3f s (%s)", *r.t_fall_s,
                  r.fall_reason.substr(0, r.fall_reason.find(" t_fall_s=")).c_str());
  else
    std::snprintf(buf, sizeof buf, "%s, no fall in %.2f s", StatusName(r.status), r.sim_time_s);
  return buf;
}

ReplayRun RunOf(const std::string& label, const Trace& trace, const EpisodeResult& result, const Campaign& c,
                const std::string& db_path) {
  ReplayRun run;
  run.label = label;
  run.trace = trace;
  run.result = result;
  run.urdf = UrdfOf(c, db_path);
  return run;
}

/// The first differing event of the pair (gaitproof diff's triage, report/diff.h), on A's clock.
std::optional<ReplayMark> FirstDifference(const std::string& a_db, const std::string& b_db, std::int64_t index,
                                          const Trace& ta, const Trace& tb) {
  const CampaignAnalysis a = AnalyzeDatabase(a_db), b = AnalyzeDatabase(b_db);
  const EpisodeDigest* ea = a.Find(index);
  const EpisodeDigest* eb = b.Find(index);
  if (!ea || !eb) return std::nullopt;
  auto first_push = [](const EpisodeDigest& e) {
    double t = std::numeric_limits<double>::infinity();
    for (const auto& p : e.pushes) t = std::min(t, p.t_s);
    return std::isfinite(t) ? t : 0.0;
  };
  const TriageResult r = TriagePair(ta, tb, *ea, *eb, a.campaign.limits, b.campaign.limits, first_push(*ea),
                                    first_push(*eb), DiffThresholds{});
  if (!r.first_t_s) return std::nullopt;
  return ReplayMark{*r.first_t_s, "first difference: " + r.first_kind + (r.first_detail.empty() ? "" : " (" + r.first_detail + ")")};
}

}  // namespace

void CheckOutputFile(const std::string& path) {
  const fs::path p(path);
  if (p.filename().empty()) throw InputError("--html: '" + path + "' names a folder, expected a file");
  std::error_code ec;
  if (fs::is_directory(p, ec)) throw InputError("--html: '" + path + "' is a folder, expected a file");
  CheckFolder(p.parent_path().empty() ? fs::path(".") : p.parent_path(), "--html " + path);
}

void WriteReplayPage(const std::string& db_path, std::int64_t index, const Trace& trace, const EpisodeResult& result,
                     const std::string& against_db, const EpisodeReplayer& replay, const std::string& html_path) {
  if (!ReplayPagesAvailable()) ReplayPageHtml(ReplayPageData{});  // throws, saying why
  const Campaign c = StoredCampaignOf(db_path);
  ReplayPageData page;
  page.foot = c.robot.spec.foot;
  page.com_height_m = c.robot.spec.com_height_m;
  page.dt_s = c.controller.period_s;
  page.title = db_path + " episode " + std::to_string(index);
  if (against_db.empty()) {
    page.subtitle = "campaign " + c.name + ", plant " + c.plant + ": " + Outcome(result);
    page.runs.push_back(RunOf(c.plant, trace, result, c, db_path));
  } else {
    const Campaign cb = StoredCampaignOf(against_db);
    if (std::abs(cb.controller.period_s - c.controller.period_s) > 1e-12)
      throw InputError(against_db + ": controller.period_s " + std::to_string(cb.controller.period_s) + " differs from " +
                       db_path + "'s " + std::to_string(c.controller.period_s) + ": the two cannot share a clock");
    Trace tb;
    EpisodeResult stored_b;
    const EpisodeResult rb = replay(against_db, index, &tb, &stored_b);
    page.title += " against " + against_db;
    page.subtitle = "A " + c.plant + ": " + Outcome(result) + "; B " + cb.plant + ": " + Outcome(rb);
    page.runs.push_back(RunOf("A: " + c.plant, trace, result, c, db_path));
    page.runs.push_back(RunOf("B: " + cb.plant, tb, rb, cb, against_db));
    page.first_difference = FirstDifference(db_path, against_db, index, trace, tb);
  }
  WriteFileAtomically(html_path, ReplayPageHtml(page));
}

std::size_t WriteReplayPages(const std::string& db_path, const std::vector<std::int64_t>& episodes,
                             const std::string& dir, const std::string& against_db, const EpisodeReplayer& replay) {
  if (!ReplayPagesAvailable()) ReplayPageHtml(ReplayPageData{});  // throws, saying why
  if (episodes.empty()) throw InputError("--episodes: expected at least one episode index");
  std::error_code ec;
  const fs::path d(dir);
  if (fs::exists(d, ec) && !fs::is_directory(d, ec)) throw InputError("--html-dir: '" + dir + "' is not a folder");
  CheckFolder(fs::exists(d, ec) ? d : (d.has_parent_path() ? d.parent_path() : fs::path(".")), "--html-dir " + dir);
  {
    // Every index is checked before any episode runs: a refused list writes nothing.
    auto store = ResultStore::Open(db_path, true);
    const Campaign c = LoadResolvedCampaign(store->ReadManifest().config, db_path + " (manifest)");
    const bool sampled = store->Kind() == "sampled";
    const std::int64_t rows = sampled ? TotalEpisodes(c) : 0;
    for (std::int64_t i : episodes) {
      if (sampled && (i < 0 || i >= rows))
        throw InputError(db_path + ": --episodes " + std::to_string(i) + " is outside [0, " + std::to_string(rows) + ")");
      if (!sampled && store->Read(i).scenario.is_null())
        throw InputError(db_path + ": episode " + std::to_string(i) + " has no stored scenario to replay");
    }
  }
  fs::create_directories(d, ec);
  if (ec) throw RuntimeFailure("--html-dir: cannot create '" + dir + "': " + ec.message());
  std::size_t reproduced = 0;
  for (std::int64_t i : std::set<std::int64_t>(episodes.begin(), episodes.end())) {
    Trace trace;
    EpisodeResult stored;
    const EpisodeResult again = replay(db_path, i, &trace, &stored);
    if (Reproduces(stored, again)) ++reproduced;
    WriteReplayPage(db_path, i, trace, again, against_db, replay, (d / ReplayPageFileName(i)).string());
  }
  return reproduced;
}

}  // namespace gaitproof
