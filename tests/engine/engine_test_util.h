#pragma once
// Helpers for engine tests: campaign files written to a scratch folder.
#include <filesystem>
#include <fstream>
#include <string>

#include "store/result.h"
#include "store/store.h"

namespace gaitproof::testing {

inline std::filesystem::path ScratchDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "gaitproof_tests" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes a campaign file into `dir` whose robot and requirements point at the repository's.
inline std::string WriteCampaign(const std::filesystem::path& dir, const std::string& file,
                                 const std::string& body) {
  const std::string root = GAITPROOF_SOURCE_DIR;
  const auto path = dir / file;
  std::ofstream out(path);
  out << "robot: " << root << "/spec/robots/gtx3.yaml\n"
      << "requirements: " << root << "/spec/requirements/walking.yaml\n"
      << body;
  return path.string();
}

/// The `export` text of a results database: one JSON line per episode, by index.
inline std::string ExportText(const std::string& db) {
  std::string out;
  ResultStore::Open(db, true)->ForEach([&](const EpisodeResult& r) { out += ResultToJson(r).dump() + "\n"; });
  return out;
}

}  // namespace gaitproof::testing
