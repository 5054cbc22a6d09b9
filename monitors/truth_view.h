#pragma once
/// Read-only helpers the monitors share to interpret Truth (seam.h). Allocation-free.
#include "core/polygon.h"
#include "core/robot_spec.h"
#include "core/seam.h"

namespace gaitproof {

/// The support polygon of the feet Truth reports in contact (docs/monitors.md §1.1): one sole, the
/// hull of both, or n = 0 when no foot is in contact. Uses the true foot poses, in {W}.
ConvexPolygon TruthSupportPolygon(const FootSpec& foot, const Truth& truth);

/// True when every state quantity of Truth a monitor reads is finite: time, COM position and
/// velocity, foot poses, ω0, g_eff, tilt, COM height, and the ZMP when it is flagged valid.
bool TruthIsFinite(const Truth& truth);

/// The capture point ξ = c + ċ/ω0 in the stance-ankle frame {A} of Truth.support.
/// Not finite when ω0 ≤ 0 or the state is not finite.
Vec2 CapturePointInStanceFrame(const Truth& truth);

}  // namespace gaitproof
