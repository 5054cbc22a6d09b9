// Fuzz target: the GTX-III URDF loader (urdfdom, then the model checks of robot_model.cc).
#include "fuzz_util.h"
#include "plants/gtx3/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = gaitproof::fuzzing::WriteInput(data, size, "input.urdf");
  return gaitproof::fuzzing::Expect([&] { (void)gaitproof::gtx3::LoadRobotModel(path); });
}
