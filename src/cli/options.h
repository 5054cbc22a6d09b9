#pragma once
/// The option layer every command shares: one kind of value, one check, one set of bounds.
///
/// Every value is checked as the text it was given, before it is converted and before the
/// command runs, so a refusal (exit 2, CLI11's "OPTION: message") writes nothing:
///
/// * integers: decimal digits with an optional '-', no blank, no overflow, within the bounds;
/// * reals: a finite number (no nan, no inf) within the bounds;
/// * text: never empty;
/// * paths: never empty; an input path that cannot be a file (a symbolic link loop, a name
///   under a regular file, a name too long) and an output path that cannot be written (its
///   nearest existing folder is a file, read-only, or a virtual file system such as /proc)
///   are refused naming the path.
///
/// The bounds are the table in docs/commands.md ("Option values").
#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

namespace gaitproof::cli {

constexpr int kMaxThreads = 1024;
/// 2^53: the largest integer every JSON reader holds exactly (seeds are stored in JSON).
constexpr std::int64_t kMaxSeed = 9007199254740992;
constexpr std::int64_t kMaxEpisodes = 1000000000000;
/// envelope: 3600 directions is one every 0.1 degree; 1000 phases one every 0.1 % of a step.
constexpr int kMaxDirections = 3600;
constexpr int kMaxPhases = 1000;
constexpr double kMaxImpulseNs = 1e6;
/// envelope --duration: a push longer than this is no push (the episodes last seconds).
constexpr double kMaxPulseS = 60.0;
/// sensitivity --bootstrap.
constexpr std::int64_t kMaxBootstrap = 100000;

/// Refused unless an integer in [lo, hi].
CLI::Validator IntegerIn(std::int64_t lo, std::int64_t hi);
/// Refused unless a finite real in [lo, hi] (`open_lo`: in (lo, hi]).
CLI::Validator RealIn(double lo, double hi, bool open_lo = false);
/// Refused when empty.
CLI::Validator NonEmpty();
/// A file or database to read: refused when empty or when it cannot be a file (see above).
/// A missing file is left to the command, which names what it expected there.
CLI::Validator InputPath();
/// A folder or file to write: refused when empty or when it cannot be written (see above).
CLI::Validator OutputPath();

/// The reason `path` cannot be read as a file, or "" (no check of existence).
std::string InputPathProblem(const std::string& path);
/// The reason nothing can be written at `path`, or "".
std::string OutputPathProblem(const std::string& path);

/// --threads: worker threads, 1 to kMaxThreads (absent: all cores).
CLI::Option* AddThreads(CLI::App* cmd, int* threads, const std::string& help);
/// --seed: 0 to kMaxSeed.
CLI::Option* AddSeed(CLI::App* cmd, std::int64_t* seed, const std::string& help);
CLI::Option* AddSeed(CLI::App* cmd, std::uint64_t* seed, const std::string& help);
/// An integer option in [lo, hi].
CLI::Option* AddInteger(CLI::App* cmd, const std::string& name, std::int64_t* v, std::int64_t lo, std::int64_t hi,
                        const std::string& help);
CLI::Option* AddInteger(CLI::App* cmd, const std::string& name, int* v, int lo, int hi, const std::string& help);
/// A real option in [lo, hi] (`open_lo`: (lo, hi]).
CLI::Option* AddReal(CLI::App* cmd, const std::string& name, double* v, double lo, double hi, const std::string& help,
                     bool open_lo = false);
/// A text option (never empty).
CLI::Option* AddText(CLI::App* cmd, const std::string& name, std::string* v, const std::string& help);
/// A file read (never empty, InputPath).
CLI::Option* AddInput(CLI::App* cmd, const std::string& name, std::string* v, const std::string& help);
CLI::Option* AddInputs(CLI::App* cmd, const std::string& name, std::vector<std::string>* v, const std::string& help);
/// A folder or file written (never empty, OutputPath).
CLI::Option* AddOutput(CLI::App* cmd, const std::string& name, std::string* v, const std::string& help);

}  // namespace gaitproof::cli
