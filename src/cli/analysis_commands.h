#pragma once
/// The analysis subcommands of the gaitproof command line (they search chosen scenarios):
///
///   gaitproof envelope CAMPAIGN.yaml --out DIR [--directions N] [--phases M] [--resolution J]
///                      [--max-impulse J] [--duration S] [--threads N] [--quiet]
///
/// Their callbacks set `exit_code`; InputError / RuntimeFailure propagate to main's mapping
/// (exit 2 / 3).
#include <CLI/CLI.hpp>

#include "cli/report_commands.h"

namespace gaitproof {

void RegisterAnalysisCommands(CLI::App& app, int& exit_code);

/// `certify CAMPAIGN.yaml --until-decided --out DIR` (analysis/until_decided.h): prints the
/// certificate (or its JSON), writes DIR/certificate.json and returns the exit code (0, 1, 4;
/// 130 when interrupted by SIGINT/SIGTERM).
int CmdCertifyUntilDecided(const ReportHooks::UntilDecided& a);

}  // namespace gaitproof
