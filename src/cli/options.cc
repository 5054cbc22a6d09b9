#include "cli/options.h"

#include <sys/stat.h>
#include <sys/statfs.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>

#include "core/error.h"
#include "core/quote.h"

namespace gaitproof::cli {

namespace {

namespace fs = std::filesystem;

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

/// Whether `text` is a decimal integer (optional '-', digits, nothing else) that fits in an
/// int64; the value in *v.
bool ParseInteger(const std::string& text, std::int64_t* v) {
  std::size_t i = text.size() > 0 && text[0] == '-' ? 1 : 0;
  if (i == text.size()) return false;
  for (std::size_t k = i; k < text.size(); ++k)
    if (text[k] < '0' || text[k] > '9') return false;
  errno = 0;
  char* end = nullptr;
  const long long x = std::strtoll(text.c_str(), &end, 10);
  if (errno == ERANGE || end != text.c_str() + text.size()) return false;
  *v = static_cast<std::int64_t>(x);
  return true;
}

bool ParseReal(const std::string& text, double* v) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return false;
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(x)) return false;
  *v = x;
  return true;
}

/// Filesystems on which nothing is stored: a path there is never an output.
bool IsVirtualFileSystem(const std::string& path) {
  struct statfs s {};
  if (::statfs(path.c_str(), &s) != 0) return false;
  constexpr long kProc = 0x9fa0, kSys = 0x62656572, kDebug = 0x64626720, kCgroup = 0x27e0eb, kCgroup2 = 0x63677270;
  const long t = static_cast<long>(s.f_type);
  return t == kProc || t == kSys || t == kDebug || t == kCgroup || t == kCgroup2;
}

}  // namespace

CLI::Validator IntegerIn(std::int64_t lo, std::int64_t hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& v) {
        std::int64_t x = 0;
        if (!ParseInteger(v, &x)) return "expected an integer in " + range + ", got " + QuoteInput(v);
        if (x < lo || x > hi) return "expected an integer in " + range + ", got " + v;
        return std::string();
      },
      "INT in " + range, "integer");
}

CLI::Validator RealIn(double lo, double hi, bool open_lo) {
  const std::string range = (open_lo ? "(" : "[") + Num(lo) + ", " + Num(hi) + "]";
  return CLI::Validator(
      [lo, hi, open_lo, range](std::string& v) {
        double x = 0.0;
        if (!ParseReal(v, &x)) return "expected a finite number in " + range + ", got " + QuoteInput(v);
        if (x < lo || x > hi || (open_lo && x == lo)) return "expected a number in " + range + ", got " + v;
        return std::string();
      },
      "REAL in " + range, "real");
}

CLI::Validator NonEmpty() {
  return CLI::Validator(
      [](std::string& v) { return v.empty() ? std::string("expected a value, got an empty string") : std::string(); },
      "NON-EMPTY", "non-empty");
}

std::string InputPathProblem(const std::string& path) {
  if (path.empty()) return "expected a path, got an empty string";
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 || errno == ENOENT) return "";
  const int e = errno;
  if (e == ENOTDIR) return path + ": a part of the path is a file, not a folder";
  if (e == ELOOP) return path + ": a loop of symbolic links";
  return path + ": " + std::strerror(e);
}

std::string OutputPathProblem(const std::string& path) {
  if (path.empty()) return "expected a path, got an empty string";
  // The path itself, then its nearest existing folder: what a write would meet first.
  fs::path p = fs::path(path).lexically_normal();
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0 && errno != ENOENT) {
    const int e = errno;
    if (e == ENOTDIR) return path + ": a part of the path is a file, not a folder";
    if (e == ELOOP) return path + ": a loop of symbolic links";
    return path + ": " + std::strerror(e);
  }
  fs::path existing = p;
  while (::stat(existing.c_str(), &st) != 0) {
    if (existing == "." || existing == "/") return "";  // left to the write, which names its error
    const fs::path up = existing.parent_path();
    existing = up.empty() ? fs::path(".") : up;
  }
  if (!S_ISDIR(st.st_mode) && existing != p) return path + ": " + existing.string() + " is a file, not a folder";
  const fs::path folder = S_ISDIR(st.st_mode) ? existing : existing.parent_path().empty() ? fs::path(".") : existing.parent_path();
  if (IsVirtualFileSystem(folder.string()))
    return path + ": " + folder.string() + " is on a virtual file system (/proc, /sys): nothing can be written there";
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    return path + ": cannot write in " + folder.string() + " (" + std::strerror(errno) + ")";
  return "";
}

CLI::Validator InputPath() {
  return CLI::Validator([](std::string& v) { return InputPathProblem(v); }, "PATH", "input path");
}

CLI::Validator OutputPath() {
  return CLI::Validator([](std::string& v) { return OutputPathProblem(v); }, "PATH", "output path");
}

CLI::Option* AddThreads(CLI::App* cmd, int* threads, const std::string& help) {
  return cmd->add_option("--threads", *threads, help)->check(IntegerIn(1, kMaxThreads));
}

CLI::Option* AddSeed(CLI::App* cmd, std::int64_t* seed, const std::string& help) {
  return cmd->add_option("--seed", *seed, help)->check(IntegerIn(0, kMaxSeed));
}

CLI::Option* AddSeed(CLI::App* cmd, std::uint64_t* seed, const std::string& help) {
  return cmd->add_option("--seed", *seed, help)->check(IntegerIn(0, kMaxSeed));
}

CLI::Option* AddInteger(CLI::App* cmd, const std::string& name, std::int64_t* v, std::int64_t lo, std::int64_t hi,
                        const std::string& help) {
  return cmd->add_option(name, *v, help)->check(IntegerIn(lo, hi));
}

CLI::Option* AddInteger(CLI::App* cmd, const std::string& name, int* v, int lo, int hi, const std::string& help) {
  return cmd->add_option(name, *v, help)->check(IntegerIn(lo, hi));
}

CLI::Option* AddReal(CLI::App* cmd, const std::string& name, double* v, double lo, double hi, const std::string& help,
                     bool open_lo) {
  return cmd->add_option(name, *v, help)->check(RealIn(lo, hi, open_lo));
}

CLI::Option* AddText(CLI::App* cmd, const std::string& name, std::string* v, const std::string& help) {
  return cmd->add_option(name, *v, help)->check(NonEmpty());
}

CLI::Option* AddInput(CLI::App* cmd, const std::string& name, std::string* v, const std::string& help) {
  return cmd->add_option(name, *v, help)->check(InputPath());
}

CLI::Option* AddInputs(CLI::App* cmd, const std::string& name, std::vector<std::string>* v, const std::string& help) {
  return cmd->add_option(name, *v, help)->check(InputPath());
}

CLI::Option* AddOutput(CLI::App* cmd, const std::string& name, std::string* v, const std::string& help) {
  return cmd->add_option(name, *v, help)->check(OutputPath());
}

}  // namespace gaitproof::cli
