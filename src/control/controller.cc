#include "control/controller.h"

#include "control/capture_step.h"
#include "control/open_loop.h"
#include "core/error.h"

namespace gaitproof {

std::unique_ptr<Controller> MakeController(const ControllerOptions& options, const RobotSpec& spec) {
  if (options.kind == "capture_step")
    return std::make_unique<control::CaptureStepController>(options, spec);
  if (options.kind == "open_loop") return std::make_unique<control::OpenLoopController>(options, spec);
  throw InputError("controller: unknown kind '" + options.kind +
                   "' (expected 'capture_step' or 'open_loop')");
}

}  // namespace gaitproof
