#include <catch2/catch.hpp>

// Built with OpenTURNS only (scripts/setup.sh installs it); without it there is no sensitivity.
#ifdef GAITPROOF_HAVE_ESTIMATE

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/sensitivity.h"
#include "core/error.h"

using namespace gaitproof;

namespace {

const double kPi = 3.14159265358979323846;

struct KnownIndices {
  std::vector<double> first, total;
};

/// Ishigami: sin x1 + a sin² x2 + b x3⁴ sin x1, x uniform on [-π, π]³ (a = 7, b = 0.1).
double Ishigami(const std::vector<double>& u) {
  const double x1 = -kPi + 2 * kPi * u[0], x2 = -kPi + 2 * kPi * u[1], x3 = -kPi + 2 * kPi * u[2];
  return std::sin(x1) + 7.0 * std::pow(std::sin(x2), 2) + 0.1 * std::pow(x3, 4) * std::sin(x1);
}

KnownIndices IshigamiTruth() {
  const double a = 7.0, b = 0.1, p4 = std::pow(kPi, 4), p8 = std::pow(kPi, 8);
  const double v1 = 0.5 * std::pow(1.0 + b * p4 / 5.0, 2), v2 = a * a / 8.0, v13 = 8.0 * b * b * p8 / 225.0;
  const double v = v1 + v2 + v13;
  return {{v1 / v, v2 / v, 0.0}, {(v1 + v13) / v, v2 / v, v13 / v}};
}

/// The indicator of an intersection: 1{u1 < p1}·1{u2 < p2}, u3 inert. With p = p1 p2,
/// V = p(1 - p), V1 = p2² p1(1 - p1), V2 = p1² p2(1 - p2), S_Ti = 1 - V_j / V.
double Product(const std::vector<double>& u) { return (u[0] < 0.5 ? 1.0 : 0.0) * (u[1] < 0.3 ? 1.0 : 0.0); }

KnownIndices ProductTruth() {
  const double p1 = 0.5, p2 = 0.3, p = p1 * p2, v = p * (1 - p);
  const double v1 = p2 * p2 * p1 * (1 - p1), v2 = p1 * p1 * p2 * (1 - p2);
  return {{v1 / v, v2 / v, 0.0}, {1 - v2 / v, 1 - v1 / v, 0.0}};
}

/// splitmix64: a hash of an episode index to a uniform value, standing in for the episode's
/// random streams (seed, index).
double Draw(std::uint64_t e) {
  std::uint64_t z = e + 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

template <class F>
SobolOutput Indices(F f, std::size_t n, const SobolSettings& s) {
  const auto design = SobolDesign(n, s);
  std::vector<double> y;
  for (const auto& u : design) y.push_back(f(u));
  return SobolIndices(design, y, s, "y");
}

/// Each index within `tol` of the truth; returns how many of the 2n intervals cover the truth.
int Check(const SobolOutput& o, const KnownIndices& t, double tol) {
  REQUIRE(o.defined);
  int covered = 0;
  for (std::size_t k = 0; k < t.first.size(); ++k) {
    const SobolIndex& x = o.inputs[k];
    INFO("input " << k << ": S " << x.first << " [" << x.first_lo << ", " << x.first_hi << "] vs " << t.first[k]
                  << "; ST " << x.total << " [" << x.total_lo << ", " << x.total_hi << "] vs " << t.total[k]);
    CHECK(std::abs(x.first - t.first[k]) < tol);
    CHECK(std::abs(x.total - t.total[k]) < tol);
    CHECK(x.first_lo <= x.first_hi);
    CHECK(x.total_lo <= x.total_hi);
    covered += (x.first_lo <= t.first[k] && t.first[k] <= x.first_hi) ? 1 : 0;
    covered += (x.total_lo <= t.total[k] && t.total[k] <= x.total_hi) ? 1 : 0;
  }
  return covered;
}

}  // namespace

TEST_CASE("Sobol' indices of the Ishigami function meet the analytic ones with each OpenTURNS estimator") {
  const KnownIndices t = IshigamiTruth();
  CHECK(t.first[0] == Approx(0.3139).margin(1e-4));
  CHECK(t.total[2] == Approx(0.2437).margin(1e-4));
  for (const char* est : {"saltelli", "jansen", "martinez", "mauntz"}) {
    INFO("estimator " << est);
    SobolSettings s;
    s.estimator = est;
    s.size = 10000;
    s.seed = 3;
    s.bootstrap = 100;
    const SobolOutput o = Indices(Ishigami, 3, s);
    const int covered = Check(o, t, 0.05);
    // 6 intervals at 95 %: 4 or more covering (binomial tail below 0.3 %).
    CHECK(covered >= 4);
    WARN(est << ": " << covered << " of 6 intervals cover the truth");
  }
}

TEST_CASE("Sobol' indices of an intersection's failure indicator meet the analytic ones") {
  const KnownIndices t = ProductTruth();
  for (const char* est : {"saltelli", "jansen", "martinez", "mauntz"}) {
    INFO("estimator " << est);
    SobolSettings s;
    s.estimator = est;
    s.size = 10000;
    s.seed = 5;
    s.bootstrap = 100;
    const SobolOutput o = Indices(Product, 3, s);
    const int covered = Check(o, t, 0.05);
    CHECK(covered >= 4);
    WARN(est << ": " << covered << " of 6 intervals cover the truth");
  }
}

TEST_CASE("An episode-index input floor(u·2^31) carries the variance of the draws it keys") {
  // y = u1 + W(e), W the episode's own uniform draw: S1 = S_draws = 1/2, no interaction.
  SobolSettings s;
  s.estimator = "martinez";
  s.size = 8000;
  s.seed = 11;
  s.bootstrap = 100;
  const SobolOutput o = Indices(
      [](const std::vector<double>& u) {
        const auto e = static_cast<std::uint64_t>(std::floor(u[1] * 2147483648.0));
        return u[0] + Draw(e);
      },
      2, s);
  Check(o, KnownIndices{{0.5, 0.5}, {0.5, 0.5}}, 0.05);
}

TEST_CASE("Sobol' indices: the design has (n + 2)·N rows, repeats for a seed, and a constant output has none") {
  SobolSettings s;
  s.size = 50;
  const auto a = SobolDesign(4, s), b = SobolDesign(4, s);
  CHECK(a.size() == 6 * 50);
  CHECK(a == b);
  // Row N + k is B's row k; E_i (rows (2 + i)·N + k) is A's row k with column i from B.
  for (std::size_t k = 0; k < 50; ++k)
    for (std::size_t i = 0; i < 4; ++i)
      for (std::size_t j = 0; j < 4; ++j) CHECK(a[(2 + i) * 50 + k][j] == (i == j ? a[50 + k][j] : a[k][j]));
  const SobolOutput o = SobolIndices(a, std::vector<double>(a.size(), 1.0), s, "y");
  CHECK_FALSE(o.defined);
  CHECK(o.note.find("constant") != std::string::npos);
  SobolSettings bad = s;
  bad.size = 1;
  CHECK_THROWS_AS(SobolDesign(2, bad), InputError);
  bad = s;
  bad.estimator = "sobol";
  CHECK_THROWS_AS(SobolDesign(2, bad), InputError);
}

#endif
