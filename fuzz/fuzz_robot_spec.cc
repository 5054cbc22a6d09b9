// Fuzz target: the robot spec loader and every plant's section of it (ResolveRobotSpec).
#include "core/robot_spec.h"
#include "engine/plants.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = gaitproof::fuzzing::WriteInput(data, size, "spec_input.yaml");
  return gaitproof::fuzzing::Expect([&] {
    const gaitproof::RobotSpec spec = gaitproof::LoadRobotSpec(path);
    (void)gaitproof::ResolveRobotSpec(spec, path);
  });
}
