// Fuzz target: the formula parser (stl::Parse), then, for what parses, the bounds in samples
// (Discretise) and the offline evaluation over a short trace: the whole path of `stl check`.
// fuzz/formula.dict gives libFuzzer the language's words (docs/fuzzing.md).
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "stl/stl.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace stl = gaitproof::stl;
  static const std::vector<stl::Signal> signals = {
      {"time_s", "s"}, {"zmp_margin", "m"}, {"cp_margin", "m"}, {"com_x_m", "m"}, {"fell", "flag"}};
  static const std::map<std::string, double> constants = {{"tol_s", 0.024}, {"h_m", 0.3}};
  const std::string text(reinterpret_cast<const char*>(data), size);
  return gaitproof::fuzzing::Expect([&] {
    stl::Formula f = stl::Parse(text, signals, constants);
    stl::Discretise(f, 0.01);
    constexpr std::size_t kSamples = 16;
    static std::vector<std::vector<double>> columns = [] {
      std::vector<std::vector<double>> c(5, std::vector<double>(kSamples));
      for (std::size_t k = 0; k < kSamples; ++k) {
        const double t = 0.01 * static_cast<double>(k);
        c[0][k] = t;
        c[1][k] = 0.05 * std::sin(7.0 * t);
        c[2][k] = 0.02 - t;
        c[3][k] = t * t;
        c[4][k] = k > 10 ? 1.0 : 0.0;
      }
      return c;
    }();
    std::vector<const double*> ptrs;
    for (const auto& c : columns) ptrs.push_back(c.data());
    (void)stl::EvaluateOffline(f, ptrs, kSamples);
  });
}
