#pragma once
/// `gaitproof stl check TRACE.csv (--formula F | --requirements FILE --id ID)`: the offline
/// robustness of a formula (stl/stl.h) over a trace CSV whose columns are its signals (what
/// `gaitproof replay --trace` writes, docs/requirements.md §6). Prints the robustness at the
/// first sample, the time of its worst point and of the first violation; exits 1 when it is
/// negative, 2 on bad input.
#include <CLI/CLI.hpp>

namespace gaitproof {

void RegisterStlCommands(CLI::App& app, int& exit_code);

}  // namespace gaitproof
