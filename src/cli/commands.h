#pragma once
/// The command line as a library: every command registered on a CLI11 app, and the program's
/// main. The executable is gaitproof_main.cc; the option fuzz target (fuzz/fuzz_options.cc)
/// parses argument vectors with the same app, stopped before any command runs.
#include <CLI/CLI.hpp>

#include <memory>

namespace gaitproof::cli {

/// Registers every command on `app` (the subcommands and their options, each checked by the
/// option layer, cli/options.h); a command's callback runs it and sets `exit_code`. The
/// returned object holds what the callbacks read: keep it while `app` parses.
std::shared_ptr<void> RegisterAllCommands(CLI::App& app, int& exit_code);

/// The program: parses argv, runs the command, returns the exit code (0 done, 1 a verdict
/// failed, 2 bad input, 3 runtime failure, 130 interrupted).
int Main(int argc, char** argv);

}  // namespace gaitproof::cli
