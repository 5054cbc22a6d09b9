#pragma once
/// Writing a file so that it is either whole or absent; names that become paths.
#include <string>

namespace gaitproof {

/// Writes `content` to `path` through a temporary file in the same folder (fsync, rename): a
/// reader sees the old file or the new one, never a part. Throws RuntimeFailure naming the path.
void WriteFileAtomically(const std::string& path, const std::string& content);

/// Why `name` cannot be one folder of its own inside another (a campaign's name becomes
/// reports/out/<name>/), or "" when it can: never empty, '.', '..', a '/' or longer than 255
/// bytes.
std::string PathComponentProblem(const std::string& name);

class ConfigNode;
/// Refuses (InputError at `report_at`, saying `what` was expected) a node `n` that is not a map
/// with at least one key: a robot spec read as the base of an override, or given inline.
void ExpectNonEmptyMap(const ConfigNode& n, const ConfigNode& report_at, const std::string& what);

}  // namespace gaitproof
