#include <catch2/catch.hpp>

#include <cmath>

#include "core/random.h"

using namespace gaitproof;

TEST_CASE("Random streams are pure functions of (seed, episode, purpose, n)") {
  RandomStream a(2025, 7, "fault/0/force"), b(2025, 7, "fault/0/force");
  for (int i = 0; i < 100; ++i) REQUIRE(a.Next64() == b.Next64());
  RandomStream c(2025, 8, "fault/0/force"), d(2025, 7, "fault/1/force"), e(2026, 7, "fault/0/force");
  RandomStream a2(2025, 7, "fault/0/force");
  const auto first = a2.Next64();
  CHECK(c.Next64() != first);
  CHECK(d.Next64() != first);
  CHECK(e.Next64() != first);
  RandomStream p(1, 1, "p");
  CHECK(p.Derive("x").Next64() != p.Derive("y").Next64());
}

TEST_CASE("Uniform and normal draws have the right moments") {
  RandomStream r(1, 0, "moments");
  const int n = 200000;
  double s = 0, s2 = 0, ns = 0, ns2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.Uniform(-10.0, 10.0);
    REQUIRE(u >= -10.0);
    REQUIRE(u < 10.0);
    s += u;
    s2 += u * u;
    const double z = r.Normal();
    ns += z;
    ns2 += z * z;
  }
  CHECK(std::abs(s / n) < 0.05);
  CHECK(s2 / n == Approx(100.0 / 3.0).epsilon(0.01));
  CHECK(std::abs(ns / n) < 0.01);
  CHECK(ns2 / n == Approx(1.0).epsilon(0.01));
}
