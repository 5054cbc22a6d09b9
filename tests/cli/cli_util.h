#pragma once
// Running the real gaitproof binary from the command-line tests.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace gaitproof::cli_testing {

struct Outcome {
  int exit_code;
  std::string output;  // stdout and stderr
};

/// Runs `gaitproof ARGS` through the shell; returns its exit code and its combined output.
inline Outcome Run(const std::string& args) {
  const std::string cmd = std::string(GAITPROOF_EXE) + " " + args + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p)) out += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// A fresh, empty scratch folder <tmp>/<group>/<name>.
inline std::filesystem::path Scratch(const std::string& group, const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / group / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace gaitproof::cli_testing
