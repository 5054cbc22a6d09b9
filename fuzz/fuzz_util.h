#pragma once
// Helpers for the fuzz targets (fuzz/README.md). Every loader of gaitproof reads files, so a
// target writes its input to a scratch file and calls the loader on that path. The contract
// under test: malformed input gives an InputError (exit 2 from the command line), nothing
// else; any other exception, a crash or a sanitizer report is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"

namespace gaitproof::fuzzing {

/// A per-process scratch folder holding `spec` and `plants` links to the repository, so that a
/// campaign written to <scratch>/campaigns/ resolves `../spec/...` as the shipped ones do.
inline const std::filesystem::path& Scratch() {
  static const std::filesystem::path dir = [] {
    namespace fs = std::filesystem;
    const fs::path d = fs::temp_directory_path() / ("gaitproof_fuzz_" + std::to_string(getpid()));
    fs::create_directories(d / "campaigns");
    std::error_code ec;
    for (const char* link : {"spec", "plants"})
      fs::create_directory_symlink(fs::path(GAITPROOF_SOURCE_DIR) / link, d / link, ec);
    return d;
  }();
  return dir;
}

/// Writes the input to <scratch>/<relative> and returns the path.
inline std::string WriteInput(const std::uint8_t* data, std::size_t size, const std::string& relative) {
  const std::filesystem::path p = Scratch() / relative;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p.string();
}

/// Runs `load`; an InputError is the expected answer to bad input, anything else escapes (and
/// libFuzzer reports it as a crash).
template <class F>
int Expect(F&& load) {
  try {
    load();
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace gaitproof::fuzzing
