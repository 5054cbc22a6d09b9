// Fuzz target: the requirement file loader.
#include "core/requirements.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = gaitproof::fuzzing::WriteInput(data, size, "requirements_input.yaml");
  return gaitproof::fuzzing::Expect([&] { (void)gaitproof::LoadRequirementSet(path); });
}
