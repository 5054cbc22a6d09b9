#pragma once
/// The system under test apart from the world (docs/nightly.md §4): one table that classifies
/// every key of a resolved campaign.
///
/// * **world**: the plant and its physics, the robot's hardware, the faults, the gait command,
///   the seed and the requirements. Two runs whose worlds differ follow different protocols:
///   `compare` and `history` refuse to compare them.
/// * **system under test**: the controller and the robot's software (pattern generator,
///   estimator, IK, servo gains, limits and clamps). A change there is what a regression check
///   compares; `compare` names each changed key.
/// * **run**: bookkeeping that changes neither (name, description, episode count, threads).
///
/// The world is computed from the protocol a run already stores (report/analysis.h ProtocolOf),
/// so every results database and baseline written before the split reads the same.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gaitproof {

enum class KeyClass { kWorld, kSystemUnderTest, kRun };

/// "world", "system under test", "run".
const char* KeyClassName(KeyClass c);

/// One row of the table: a dotted path into the resolved campaign (array elements share their
/// array's path), its class and why. A row covers its whole subtree unless a longer row says
/// otherwise.
struct KeyRule {
  const char* path;
  KeyClass cls;
  const char* reason;
};

/// The table, in the order docs/nightly.md §4 lists it.
const std::vector<KeyRule>& KeyTable();

/// The class of a dotted path (array indices such as "[3]" are ignored): the longest row that
/// is the path or a prefix of it at a '.'; nullopt when no row covers it.
std::optional<KeyClass> ClassOfKey(const std::string& path);

/// The protocol without its system-under-test keys. Keys no row covers stay in the world (an
/// unclassified key refuses a comparison rather than hiding a change of the world).
nlohmann::json WorldOf(const nlohmann::json& protocol);

/// Only the system-under-test keys of the protocol (nested as in the protocol).
nlohmann::json SystemUnderTestOf(const nlohmann::json& protocol);

/// SHA-256 of the canonical JSON of WorldOf(protocol).
std::string WorldHash(const nlohmann::json& protocol);

/// Leaf paths of `config` (a resolved campaign or a protocol) that no row covers.
std::vector<std::string> UnclassifiedKeys(const nlohmann::json& config);

/// "path: a vs b" for every differing system-under-test key of the two protocols (at most
/// `limit` lines; the controller and robot.limits live outside the protocol).
std::vector<std::string> SystemUnderTestChanges(const nlohmann::json& protocol_a, const nlohmann::json& protocol_b,
                                                std::size_t limit);

}  // namespace gaitproof
