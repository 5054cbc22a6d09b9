#pragma once
/// The episode replay page (docs/replay.md): one self-contained HTML file that plays an episode
/// back in 3D from its trace (engine/trace_recorder.h), the GTX-III drawn from its URDF with each
/// tick's joint angles and floating-base pose, the LIPM as its pendulum, with the overlays (COM,
/// ZMP, capture point and their paths, support polygon, footholds, pushes) and the time-series
/// panels. Two runs of one episode (two plants, two builds) share one clock on one page.
///
/// The page inlines its script (three.js, urdf-loader, uPlot: report/replay_assets.h) and its
/// data as compact JSON, each series rounded to what the eye needs; it loads nothing.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/robot_spec.h"
#include "store/result.h"
#include "store/trace.h"

namespace gaitproof {

/// One run of the episode on the page.
struct ReplayRun {
  std::string label;          ///< e.g. "gtx3", "A: lipm"
  Trace trace;                ///< the replayed trace
  EpisodeResult result;       ///< its row: the verdicts' first violations, the fall
  std::string urdf;           ///< the URDF text of a multibody plant (empty: drawn as a pendulum)
};

/// An event the page marks in time (beyond each run's violations, falls and pushes).
struct ReplayMark {
  double t_s{0.0};
  std::string label;
};

struct ReplayPageData {
  std::string title;          ///< the page's heading, e.g. "results.db episode 17"
  std::string subtitle;       ///< one line under it (campaign, plant, outcome)
  FootSpec foot;              ///< the sole about the ankle (support polygon, footholds)
  double com_height_m{0.256}; ///< z0 (the pendulum's drawing)
  double dt_s{0.008};         ///< the control period (one trace row)
  std::vector<ReplayRun> runs;        ///< one or two
  std::optional<ReplayMark> first_difference;  ///< two runs: their first differing event
};

/// The page's embedded data (what the script reads), exposed for tests.
nlohmann::json ReplayPageJson(const ReplayPageData& page);
/// The whole page. Throws RuntimeFailure when this build has no page script (built without
/// node: docs/replay.md) and InputError when a trace lacks a column the page draws.
std::string ReplayPageHtml(const ReplayPageData& page);
/// Whether this build can make replay pages.
bool ReplayPagesAvailable();

/// The file name of episode `index`'s page in a folder written by `replay --html-dir`.
std::string ReplayPageFileName(std::int64_t index);
/// The folder, beside a report's page, that its replay pages go to ("replay").
constexpr const char* kReplayFolder = "replay";
/// The command that writes the pages of `episodes` of `db_path` (beside `against`'s when not
/// empty) into `dir`.
std::string ReplayPagesCommand(const std::string& db_path, const std::vector<std::int64_t>& episodes,
                               const std::string& dir, const std::string& against = "");

/// The replay pages a report page links, made by one command (docs/replay.md §3): each linked
/// episode is added once; the page's note and the report's output name the command, which
/// writes them into the `replay` folder beside the page (or `folder`, relative to the page),
/// where every link points.
class ReplayLinks {
 public:
  /// `against`: the pages show each episode of `db_path` beside the same episode of that database.
  explicit ReplayLinks(std::string db_path, std::string against = "", std::string folder = kReplayFolder)
      : db_(std::move(db_path)), against_(std::move(against)), folder_(std::move(folder)) {}
  /// An HTML link to episode `index`'s page with `text` (already HTML), adding the episode.
  std::string Link(std::int64_t index, const std::string& text);
  bool empty() const { return episodes_.empty(); }
  const std::vector<std::int64_t>& episodes() const { return episodes_; }
  /// The command for the pages, their folder beside the page at `page_dir`.
  std::string Command(const std::string& page_dir) const;
  /// A paragraph naming the command (empty when nothing is linked).
  std::string NoteHtml(const std::string& page_dir) const;
  const std::string& db() const { return db_; }
  const std::string& against() const { return against_; }
  /// The pages' folder below `page_dir`.
  std::string Folder(const std::string& page_dir) const;

 private:
  std::string db_, against_, folder_;
  std::vector<std::int64_t> episodes_;
};

}  // namespace gaitproof
