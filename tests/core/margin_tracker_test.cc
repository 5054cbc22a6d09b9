// MarginTracker semantics (docs/monitors.md §4): 0 passes, first violation time, violation
// duration (left Riemann sum), worst margin and its first time, undefined samples.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/monitor.h"

using namespace gaitproof;

TEST_CASE("A margin of exactly 0 passes") {
  MarginTracker t;
  t.Observe(0.0, 0.0, 0.01);
  Verdict v;
  t.FillVerdict(&v);
  CHECK(v.passed);
  CHECK_FALSE(v.first_violation_s.has_value());
  CHECK(v.violation_duration_s == 0.0);
}

TEST_CASE("First violation, worst margin time and violation duration") {
  MarginTracker t;
  const double margins[] = {0.3, 0.1, -0.2, -0.5, 0.2, -0.5, 0.4};
  for (int k = 0; k < 7; ++k) t.Observe(0.1 * k, margins[k], 0.1);
  Verdict v;
  t.FillVerdict(&v);
  CHECK_FALSE(v.passed);
  REQUIRE(v.first_violation_s.has_value());
  CHECK(*v.first_violation_s == Approx(0.2));
  CHECK(v.worst_margin == -0.5);
  CHECK(v.t_worst_s == Approx(0.3));  // first time the minimum is attained
  CHECK(v.violation_duration_s == Approx(0.3));
  CHECK(v.n_samples == 7);
}

TEST_CASE("NaN and explicitly undefined samples are excluded from the min and counted") {
  MarginTracker t;
  t.Observe(0.0, std::nan(""), 0.01);
  t.ObserveUndefined(0.02);
  Verdict v;
  t.FillVerdict(&v);
  CHECK(v.n_samples == 0);
  CHECK_FALSE(v.passed);  // no samples is not a vacuous pass
  CHECK(v.reason == "no defined samples");
  CHECK(v.undefined_duration_s == Approx(0.03));
  t.Observe(0.03, 0.2, 0.01);
  Verdict w;
  t.FillVerdict(&w);
  CHECK(w.passed);
  CHECK(w.worst_margin == 0.2);
  CHECK(w.undefined_duration_s == Approx(0.03));
}
