#include "core/seam.h"

namespace gaitproof {

const char* SolverStatusName(SolverStatus s) {
  switch (s) {
    case SolverStatus::kOk: return "ok";
    case SolverStatus::kFailure: return "solver_failure";
    case SolverStatus::kNonFinite: return "non_finite";
  }
  return "unknown";
}

}  // namespace gaitproof
