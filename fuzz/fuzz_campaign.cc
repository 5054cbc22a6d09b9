// Fuzz target: the campaign loader (LoadCampaign), with the robot spec, requirement file and
// URDF it names resolved as for a shipped campaign.
#include "engine/campaign.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = gaitproof::fuzzing::WriteInput(data, size, "campaigns/input.yaml");
  return gaitproof::fuzzing::Expect([&] { (void)gaitproof::LoadCampaign(path); });
}
