// Example: gaitproof from your own code.
//
// For a few push directions, finds by bisection the largest impulse the controller survives
// when pushed once, at mid-step of the step that begins at the campaign's first push trigger,
// using the public API (include/gaitproof/gaitproof.h): load a campaign, build scenarios, run
// them, read the fall verdict. Every episode is kept in a results database, so any one of them
// replays with `gaitproof replay DB --episode I --trace FILE.csv`.
//
//   push_probe CAMPAIGN.yaml OUT.db [DIRECTIONS]
//
// The campaign's first fault must be a push (e.g. campaigns/smoke_lipm.yaml).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "gaitproof/gaitproof.h"

namespace gp = gaitproof::api;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s CAMPAIGN.yaml OUT.db [DIRECTIONS]\n", argv[0]);
    return 2;
  }
  try {
    gp::SessionOptions options;
    options.db_path = argv[2];
    options.label = "example:push_probe";
    gp::Session session = gp::Session::Load(argv[1], options);
    const int directions = argc > 3 ? std::atoi(argv[3]) : 4;
    const std::vector<gp::FaultBox> box = session.Box();
    if (box.empty() || !box[0].push) {
      std::fprintf(stderr, "%s: the campaign's first fault is not a push\n", argv[1]);
      return 2;
    }
    // The push lasts the campaign's shortest pulse; its horizontal force stays inside the box.
    const gp::Range& duration = box[0].ranges.back();
    const double pulse_s = duration.lo;
    const bool cartesian = box[0].push_form == gp::PushForm::kCartesian;
    const double max_force_N = cartesian
                                   ? std::min(std::abs(box[0].ranges[0].hi), std::abs(box[0].ranges[1].hi))
                                   : box[0].ranges[0].hi;

    std::printf("direction_deg  impulse_survived_Ns  impulse_fell_Ns  episodes\n");
    for (int d = 0; d < directions; ++d) {
      const double theta = 2.0 * M_PI * d / directions;
      // One scenario per candidate force: a single push of the first fault, at phase 0.5.
      auto scenario_for = [&](double force_N) {
        gp::Scenario s = session.EmptyScenario();
        s.faults[0].pushes.push_back(
            gp::PushOccurrence::AtPhase(0.5, {force_N * std::cos(theta), force_N * std::sin(theta), 0.0}, pulse_s));
        return s;
      };
      // The largest force along theta whose components stay in the box (a Cartesian box is a
      // square, not a disc).
      const double c = std::max(std::abs(std::cos(theta)), std::abs(std::sin(theta)));
      double lo = 0.0, hi = cartesian ? max_force_N / c : max_force_N;
      int episodes = 0;
      const std::vector<gp::EpisodeOutcome> top = session.Run({scenario_for(hi)});
      ++episodes;
      if (!top[0].fell) {
        std::printf("%13.1f  %19.4f  %15s  %8d\n", 360.0 * d / directions, hi * pulse_s, "none", episodes);
        continue;
      }
      for (int it = 0; it < 8; ++it) {
        const double mid = 0.5 * (lo + hi);
        const std::vector<gp::EpisodeOutcome> r = session.Run({scenario_for(mid)});
        ++episodes;
        (r[0].fell ? hi : lo) = mid;
      }
      std::printf("%13.1f  %19.4f  %15.4f  %8d\n", 360.0 * d / directions, lo * pulse_s, hi * pulse_s, episodes);
    }
    std::printf("episodes stored in %s\n", argv[2]);
  } catch (const gp::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "runtime failure: %s\n", e.what());
    return 3;
  }
  return 0;
}
