// engine/fault_signal: each type changes its signal as documented and records its evidence.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/error.h"
#include "engine/fault_signal.h"

using namespace gaitproof;

namespace {

ChannelFault Fault(const std::string& type, std::vector<double> value, double t0 = 1.0, double t1 = 2.0) {
  ChannelFault f;
  f.channel = "test.signal";
  f.type = type;
  f.value = std::move(value);
  f.t_start_s = t0;
  f.t_end_s = t1;
  return f;
}

/// The clean test signal: x(t) = (t, −2t), sampled every 0.01 s.
struct Run {
  std::vector<double> t;
  std::vector<std::vector<double>> out;
};

Run Drive(FaultSignal& s, double t_end = 3.0, double dt = 0.01) {
  Run r;
  for (int k = 0; k * dt < t_end; ++k) {
    const double t = k * dt;
    std::vector<double> x = {t, -2.0 * t};
    s.Apply(t, x.data());
    r.t.push_back(t);
    r.out.push_back(x);
  }
  return r;
}

FaultSignal Make(const ChannelFault& f) { return FaultSignal(f, 2, 5, RandomStream(1, 2, "noise")); }

}  // namespace

TEST_CASE("Every fault type changes its signal inside its window only, with evidence") {
  struct Case {
    ChannelFault fault;
    double effect;  // expected max |faulted − clean| (NaN: not checked exactly)
  };
  const std::vector<Case> cases = {
      {Fault("off", {}), 2.0 * 1.99},
      {Fault("dropout", {}), 2.0 * 1.99},
      {Fault("stuck", {}), 2.0 * 1.0},             // held at x(0.99); at 1.99 the gap is 1.0 on −2t
      {Fault("bias", {0.5, -0.25}), 0.5},
      {Fault("scale", {2.0, 1.0}), 1.99},
      {Fault("noise", {0.1, 0.0}), std::nan("")},
      {Fault("delay", {0.1}), 0.2},                 // −2t moves 0.2 in 0.1 s
      {Fault("intermittent", {0.1, 0.5}), std::nan("")},
      {Fault("non_finite", {}), std::numeric_limits<double>::infinity()},
  };
  for (const auto& c : cases) {
    INFO(c.fault.type);
    FaultSignal s = Make(c.fault);
    const Run r = Drive(s);
    for (std::size_t k = 0; k < r.t.size(); ++k) {
      const double t = r.t[k];
      if (t < 1.0 - 1e-9 || t >= 2.0 - 1e-9) {
        CHECK(r.out[k][0] == t);
        CHECK(r.out[k][1] == -2.0 * t);
      }
    }
    const FaultEvidence& e = s.evidence();
    CHECK(e.fault_index == 5);
    REQUIRE(e.t_active_s.has_value());
    CHECK(*e.t_active_s >= 1.0 - 1e-9);
    CHECK(*e.t_active_s < 1.2);
    REQUIRE(s.t_open_s().has_value());
    CHECK(*s.t_open_s() == Approx(1.0));
    CHECK(e.max_abs_effect > 0.0);
    if (!std::isnan(c.effect)) CHECK(e.max_abs_effect == Approx(c.effect).epsilon(1e-6));
  }
}

TEST_CASE("Fault types do what their names say") {
  {  // stuck holds the last sample before activation
    FaultSignal s = Make(Fault("stuck", {}));
    const Run r = Drive(s);
    CHECK(r.out[150][0] == Approx(0.99));
    CHECK(r.out[150][1] == Approx(-1.98));
  }
  {  // delay returns the sample 0.1 s older, and the clean one outside the window
    FaultSignal s = Make(Fault("delay", {0.1}));
    const Run r = Drive(s);
    CHECK(r.out[150][0] == Approx(1.40));
    CHECK(r.out[250][0] == Approx(2.50));
  }
  {  // delay longer than the history: the oldest sample
    FaultSignal s = Make(Fault("delay", {5.0}, 0.0, 1.0));
    const Run r = Drive(s, 1.0);
    CHECK(r.out[50][0] == 0.0);
  }
  {  // intermittent: lost for the first half of every 0.1 s, holding the last delivered sample
    FaultSignal s = Make(Fault("intermittent", {0.1, 0.5}));
    const Run r = Drive(s);
    CHECK(r.out[100][0] == Approx(0.99));  // t = 1.00: lost, holds x(0.99)
    CHECK(r.out[104][0] == Approx(0.99));  // t = 1.04: still lost
    CHECK(r.out[105][0] == Approx(1.05));  // t = 1.05: delivered
    CHECK(r.out[110][0] == Approx(1.09));  // next period: lost again
  }
  {  // noise: zero mean, roughly the std, reproducible from the stream
    FaultSignal a = Make(Fault("noise", {0.1, 0.0}, 0.0, 100.0));
    FaultSignal b = Make(Fault("noise", {0.1, 0.0}, 0.0, 100.0));
    const Run ra = Drive(a, 50.0), rb = Drive(b, 50.0);
    double sum = 0, sum2 = 0;
    for (std::size_t k = 0; k < ra.t.size(); ++k) {
      const double d = ra.out[k][0] - ra.t[k];
      sum += d;
      sum2 += d * d;
      CHECK(ra.out[k][1] == -2.0 * ra.t[k]);  // σ = 0 on the second component
      REQUIRE(ra.out[k][0] == rb.out[k][0]);
    }
    const double n = static_cast<double>(ra.t.size());
    CHECK(std::abs(sum / n) < 0.01);
    CHECK(std::sqrt(sum2 / n) == Approx(0.1).epsilon(0.05));
  }
  {  // non_finite
    FaultSignal s = Make(Fault("non_finite", {}));
    const Run r = Drive(s);
    CHECK(std::isnan(r.out[150][0]));
    CHECK(std::isinf(s.evidence().max_abs_effect));
  }
}

TEST_CASE("A closed gate keeps the fault inactive, a fault with no effect records none") {
  FaultSignal gated = Make(Fault("bias", {1.0, 1.0}, 0.0, 10.0));
  std::vector<double> x = {1.0, 2.0};
  gated.Apply(0.0, x.data(), false);
  CHECK(x[0] == 1.0);
  CHECK_FALSE(gated.active());
  CHECK_FALSE(gated.evidence().t_active_s);
  gated.Apply(0.01, x.data(), true);
  CHECK(x[0] == 2.0);
  CHECK(gated.active());
  CHECK(*gated.evidence().t_active_s == 0.01);

  FaultSignal zero = Make(Fault("bias", {0.0, 0.0}, 0.0, 10.0));
  Drive(zero);
  CHECK(zero.t_open_s().has_value());
  CHECK_FALSE(zero.evidence().t_active_s.has_value());
  CHECK(zero.evidence().max_abs_effect == 0.0);
}

TEST_CASE("Bad fault parameters are input errors naming the channel") {
  CHECK_THROWS_WITH(FaultSignal::Check(Fault("wobble", {}), 2), Catch::Contains("test.signal") && Catch::Contains("wobble"));
  CHECK_THROWS_WITH(FaultSignal::Check(Fault("bias", {1.0}), 2), Catch::Contains("takes 2 values"));
  CHECK_THROWS_AS(FaultSignal::Check(Fault("noise", {-1.0, 0.0}), 2), InputError);
  CHECK_THROWS_AS(FaultSignal::Check(Fault("delay", {-0.1}), 2), InputError);
  CHECK_THROWS_AS(FaultSignal::Check(Fault("intermittent", {0.0, 0.5}), 2), InputError);
  CHECK_THROWS_AS(FaultSignal::Check(Fault("intermittent", {0.1, 1.5}), 2), InputError);
  CHECK_NOTHROW(FaultSignal::Check(Fault("intermittent", {0.1, 0.5}), 2));
}
