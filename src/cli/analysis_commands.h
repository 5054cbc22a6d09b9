#pragma once
/// The analysis subcommands of the gaitproof command line (they search chosen scenarios):
///
///   gaitproof envelope CAMPAIGN.yaml --out DIR [--directions N] [--phases M] [--resolution J]
///                      [--max-impulse J] [--duration S] [--threads N] [--quiet]
///
/// Their callbacks set `exit_code`; InputError / RuntimeFailure propagate to main's mapping
/// (exit 2 / 3).
#include <CLI/CLI.hpp>

namespace gaitproof {

void RegisterAnalysisCommands(CLI::App& app, int& exit_code);

}  // namespace gaitproof
