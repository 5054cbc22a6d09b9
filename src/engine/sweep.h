#pragma once
/// Sweeps: a campaign with `sweep:` axes (engine/campaign.h, SweepAxis) is a grid of points,
/// the Cartesian product of the axes' values, first axis slowest. Point p is the campaign with
/// each axis's paths set to the point's value (loaded and validated as any resolved campaign).
/// Every point runs the campaign's episodes 0..E-1 with the same random streams, keyed by
/// (seed, episode) as in any campaign: common random numbers, so two points compare paired,
/// episode by episode.
///
/// One database holds the sweep: row g = p·E + i is episode i at point p (the manifest's
/// `episodes` is the total, points × E, so resume, shards, MPI ranks and merge work on rows as
/// for any campaign), and its params carry {"sweep": {"point": p, "episode": i, "values":
/// {axis name: value}}}.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/campaign.h"
#include "store/result.h"

namespace gaitproof {

/// One point of a sweep's grid.
struct SweepPoint {
  std::int64_t index{0};
  std::vector<double> values;  ///< one per axis
  Campaign campaign;           ///< the campaign at this point (without the sweep)
};

/// The number of points (1 without a sweep).
std::int64_t SweepPointCount(const Campaign& c);
/// Rows of the campaign's database: episodes × points.
std::int64_t TotalEpisodes(const Campaign& c);
/// Every point of the grid, each a validated campaign. An axis path that names no parameter of
/// the campaign, or a value the campaign refuses at a point, is an InputError naming `origin`
/// and the axis's key (`sweep[k].paths[j]`).
std::vector<SweepPoint> SweepPoints(const Campaign& c, const std::string& origin);
/// The campaign with each axis's paths set to `values` (one per axis, any value, not only the
/// grid's: what a sensitivity study samples), validated. Errors as SweepPoints; `label` names
/// the point in them.
Campaign CampaignAt(const Campaign& c, const std::vector<double>& values, const std::string& origin,
                    const std::string& label);
/// The point's values by axis name: {"robot.limits.zmp_y_m[1]": 0.02, ...}.
nlohmann::json SweepValuesJson(const Campaign& c, const std::vector<double>& values);
/// Makes `r` (episode i of point p, as the point's campaign ran it) row g = p·E + i of the
/// sweep's database: index, sampled origin, params.sweep.
void MarkSweepRow(const Campaign& c, const SweepPoint& p, std::int64_t episode, EpisodeResult* r);

/// Sets `value` at a dotted path (`a.b[2].c`) of a JSON document. Every step but the last must
/// exist; the last may be a key the document omits (a default the loader then checks). With
/// `scale`, the value there (a number, or every number of a distribution) is multiplied by
/// `value` instead. Throws
/// std::invalid_argument describing the first step that does not exist.
void SetJsonPath(nlohmann::json* doc, const std::string& path, double value, bool scale = false);

}  // namespace gaitproof
