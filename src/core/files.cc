#include "core/files.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/config.h"
#include "core/error.h"

namespace gaitproof {

void WriteFileAtomically(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw RuntimeFailure(path + ": cannot write: folder '" + dir.string() + "' does not exist");
  const fs::path tmp = dir / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()));
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw RuntimeFailure(path + ": cannot create temporary file: " + std::strerror(errno));
  const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const bool flushed = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!written || !flushed || !closed) {
    fs::remove(tmp, ec);
    throw RuntimeFailure(path + ": writing the temporary file failed");
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw RuntimeFailure(path + ": cannot replace the file: " + ec.message());
  }
}

std::string PathComponentProblem(const std::string& name) {
  if (name.empty()) return "expected a non-empty name";
  if (name == "." || name == "..") return "expected a name that is a folder of its own, not '" + name + "'";
  if (name.find('/') != std::string::npos) return "expected one folder name, without '/'";
  if (name.size() > 255) return "expected at most 255 characters, got " + std::to_string(name.size());
  return "";
}

void ExpectNonEmptyMap(const ConfigNode& n, const ConfigNode& report_at, const std::string& what) {
  if (!n.IsMap() || n.node().size() == 0) report_at.Fail(what);
}

}  // namespace gaitproof
