#pragma once
/// What built this binary: every results manifest carries it (STYLE: every artifact says where
/// it came from).
#include <nlohmann/json.hpp>
#include <string>

namespace gaitproof {

/// `git describe` of the tree that built the binary (generated at every build).
std::string CodeVersion();

/// The current time as ISO 8601 UTC, e.g. "2026-12-15T21:04:00Z" (manifests' created_utc).
std::string UtcNow();

/// The provenance record of this build (code version, compiler, libraries, generator, plants).
nlohmann::json BuildProvenance();

}  // namespace gaitproof
