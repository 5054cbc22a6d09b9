// Fuzz target: the baseline JSON reader used by compare and report --baseline.
#include "fuzz_util.h"
#include "report/baseline.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = gaitproof::fuzzing::WriteInput(data, size, "baseline_input.json");
  return gaitproof::fuzzing::Expect([&] { (void)gaitproof::LoadBaselineJson(path); });
}
