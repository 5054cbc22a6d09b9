#pragma once
/// The one codec of the episode record (store/result.h): what the store writes into its
/// columns, what `export` prints and what travels between processes, and back. Nothing else
/// reads or writes the record's JSON.
///
/// Text and JSON, byte for byte what they have always been (keys sorted, as nlohmann::json
/// writes objects):
///
///   params_json   {"pushes": [{"duration_s", "fault", "force_N": [x, y, z], "impulse_Ns",
///                   "phase", "plant_step"?, "plant_support"?, "profile"?, "step", "support",
///                   "t_s"}...],
///                  "faults"?: [{"channel", "fault", "max_abs_effect" (null when non-finite),
///                   "non_finite"?: true, "present", "t_active_s" (or null), "t_open_s" (or
///                   null), "type", "value"?: [...]}...],
///                  "sweep"?: {"episode", "point", "values": {axis: value}}}
///   figures_json  {"com_displacement_W_m": [x, y], "error"?, "heading_change_rad",
///                  "integrator_steps", "mean_speed_mps", "mean_step_time_s" (or null),
///                  "rhs_evaluations"}, or {"error"} for an episode that measured nothing
///   origin_json   {"kind": "sampled", "index": i} or {"kind": <chooser>, <its fields>...}
///   status        "ok" | "solver_failure" | "timeout" | "crash"
///
/// Reading is strict: a missing key, a wrong type or an unknown status is an InputError naming
/// `where` and the key (a damaged database, or one of another format), never a JSON library
/// message.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "store/result.h"

namespace gaitproof {

/// How doubles are written: as numbers (non-finite ones then dump as null, as the store and
/// `export` have always had them), or for the wire, non-finite ones as "inf", "-inf", "nan" so
/// that the value reads back bit for bit.
enum class Doubles { kPlain, kWire };

nlohmann::json PushToJson(const PushRecord& p, Doubles d = Doubles::kPlain);
nlohmann::json ParamsToJson(const EpisodeParams& p, Doubles d = Doubles::kPlain);
nlohmann::json FiguresToJson(const EpisodeFigures& f, Doubles d = Doubles::kPlain);
/// null for an absent origin.
nlohmann::json OriginToJson(const std::optional<EpisodeOrigin>& o);

EpisodeParams ParamsFromJson(const nlohmann::json& j, const std::string& where);
EpisodeFigures FiguresFromJson(const nlohmann::json& j, const std::string& where);
/// nullopt for null; otherwise an object with a string "kind".
std::optional<EpisodeOrigin> OriginFromJson(const nlohmann::json& j, const std::string& where);
/// The status of a stored name; InputError naming `where` for any other name.
EpisodeStatus StatusFromText(const std::string& name, const std::string& where);

/// A stored JSON text; InputError "<where> is not valid JSON (the database is damaged): ..."
/// when it is not.
nlohmann::json JsonFromText(const std::string& text, const std::string& where);
/// The columns' texts (episodes.params_json, episodes.figures_json, scenarios.origin_json).
std::string ParamsText(const EpisodeParams& p);
std::string FiguresText(const EpisodeFigures& f);
std::string OriginText(const std::optional<EpisodeOrigin>& o);
EpisodeParams ParamsFromText(const std::string& text, const std::string& where);
EpisodeFigures FiguresFromText(const std::string& text, const std::string& where);
std::optional<EpisodeOrigin> OriginFromText(const std::string& text, const std::string& where);

/// The SQL over episodes.params_json that counts each fault's evidence (present, effective,
/// largest effect) in one pass without reading a row in C++ (ResultStore::FaultTallies): the
/// codec owns the key names it reads. Rows: fault, present, effective, max_abs_effect.
const char* FaultTallySql();

}  // namespace gaitproof
