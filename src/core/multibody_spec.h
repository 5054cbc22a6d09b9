#pragma once
/// Parameters of the multibody (Simbody) plant, a section of the robot spec. Only the
/// multibody plant reads them; they live in core so that the spec loads and validates once.
#include <string>

#include "core/config.h"

namespace gaitproof {

struct MultibodySpec {
  std::string urdf{"plants/gtx3/gtx3.urdf"};  ///< relative to the repository root

  template <class A>
  void Visit(A& a) {
    a.Field("urdf", urdf);
  }
};

}  // namespace gaitproof
