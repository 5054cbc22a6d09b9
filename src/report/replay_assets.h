#pragma once
/// The replay page's script, bundled from web/ at build time (cmake/replay_assets.cmake).
#include <string>

namespace gaitproof {

/// False in a build made without node or web/node_modules (docs/replay.md).
bool ReplayScriptAvailable();
/// The page's script (three.js, urdf-loader, uPlot and web/src/replay.js), empty when unavailable.
std::string ReplayScript();

}  // namespace gaitproof
