// The formula language of stl/stl.h: each operator's robustness on the hand-worked traces of
// docs/requirements.md §2 (offline, online and the naive reference), and the parse and bound
// errors of §1.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "stl/stl.h"
#include "stl/stl_online.h"
#include "stl_reference.h"

using namespace gaitproof;

namespace {

const double kInf = std::numeric_limits<double>::infinity();

const std::vector<stl::Signal>& Signals() {
  static const std::vector<stl::Signal> s = {{"x", "m"}, {"y", "m"}, {"flag", "flag"}, {"count", "1"}};
  return s;
}

// The trace of docs/requirements.md §2, one sample per second.
const std::vector<std::vector<double>>& Trace() {
  static const std::vector<std::vector<double>> t = {
      {1, 3, -2, 0, 2}, {0, -1, 2, 2, -3}, {0, 0, 1, 1, 0}, {0, 0, 0, 0, 0}};
  return t;
}

stl::Formula Compile(const std::string& text, double period_s = 1.0) {
  stl::Formula f = stl::Parse(text, Signals(), {{"limit", 0.5}});
  stl::Discretise(f, period_s);
  return f;
}

std::vector<double> Offline(const stl::Formula& f, const std::vector<std::vector<double>>& trace, int node) {
  std::vector<const double*> cols;
  for (const auto& c : trace) cols.push_back(c.data());
  return stl::EvaluateOffline(f, cols, trace[0].size())[static_cast<std::size_t>(node)];
}

struct Collected {
  std::vector<double> values;
  std::vector<std::int64_t> indices;
};
void Collect(void* ctx, std::int64_t i, double v) {
  auto* c = static_cast<Collected*>(ctx);
  c->indices.push_back(i);
  c->values.push_back(v);
}

Collected Online(stl::OnlineEvaluator& ev, const std::vector<std::vector<double>>& trace) {
  Collected out;
  ev.Reset();
  std::vector<double> row(trace.size());
  for (std::size_t k = 0; k < trace[0].size(); ++k) {
    for (std::size_t s = 0; s < trace.size(); ++s) row[s] = trace[s][k];
    ev.Push(row.data(), &Collect, &out);
  }
  ev.Close(&Collect, &out);
  return out;
}

// Offline, online and reference robustness of the whole formula agree with `expected`.
void CheckAll(const std::string& text, const std::vector<double>& expected) {
  INFO(text);
  const stl::Formula f = Compile(text);
  const std::vector<double> off = Offline(f, Trace(), f.root);
  const std::vector<double> ref = test::ReferenceRobustness(f, f.root, Trace());
  CHECK(off == expected);
  CHECK(ref == expected);
  if (f.Horizon(f.root) >= 0) {
    stl::OnlineEvaluator ev(f);
    const Collected on = Online(ev, Trace());
    CHECK(on.values == expected);
    for (std::size_t i = 0; i < on.indices.size(); ++i) CHECK(on.indices[i] == static_cast<std::int64_t>(i));
  }
}

std::string ErrorOf(const std::string& text, double period_s = 0.008) {
  try {
    Compile(text, period_s);
  } catch (const stl::SyntaxError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("stl: atoms, not, and, or, implies on the hand-worked trace") {
  CheckAll("x > 0", {1, 3, -2, 0, 2});
  CheckAll("x >= 0", {1, 3, -2, 0, 2});
  CheckAll("x < 1", {0, -2, 3, 1, -1});
  CheckAll("1 > x", {0, -2, 3, 1, -1});
  CheckAll("x <= limit", {-0.5, -2.5, 2.5, 0.5, -1.5});
  CheckAll("not (x > 0)", {-1, -3, 2, 0, -2});
  CheckAll("x > 0 and y > 0", {0, -1, -2, 0, -3});
  CheckAll("x > 0 or y > 0", {1, 3, 2, 2, 2});
  CheckAll("x > 0 implies y > 0", {0, -1, 2, 2, -2});
}

TEST_CASE("stl: future operators with bounds cut at the end of the trace") {
  CheckAll("always[0,1] x > 0", {1, -2, -2, 0, 2});
  CheckAll("always[1,2] x > 0", {-2, -2, 0, 2, kInf});
  CheckAll("eventually[0,2] x > 0", {3, 3, 2, 2, 2});
  CheckAll("eventually[2,3] x > 0", {0, 2, 2, -kInf, -kInf});
  CheckAll("always x > 0", {-2, -2, -2, 0, 2});
  CheckAll("eventually x > 0", {3, 3, 2, 2, 2});
}

TEST_CASE("stl: past operators with bounds cut at the start of the trace") {
  CheckAll("historically[0,1] x > 0", {1, 1, -2, -2, 0});
  CheckAll("once[1,2] x > 0", {-kInf, 1, 3, 3, 0});
  CheckAll("historically x > 0", {1, 1, -2, -2, -2});
  CheckAll("once x > 0", {1, 3, 3, 3, 3});
}

TEST_CASE("stl: until and since, bounded and unbounded") {
  CheckAll("x > 0 until[0,2] y > 0", {1, 2, 2, 2, -3});
  CheckAll("x > 0 until[1,2] y > 0", {1, 2, -2, -3, -kInf});
  CheckAll("x > 0 until y > 0", {1, 2, 2, 2, -3});
  CheckAll("x > 0 since[0,2] y > 0", {0, 0, 2, 2, 2});
  CheckAll("x > 0 since[1,2] y > 0", {-kInf, 0, -2, 0, 2});
}

TEST_CASE("stl: a tolerated violation, the recovery pattern and the verdict body") {
  // "never 3 samples in a row below 0": the worst over t of the best of each 3-sample window.
  const stl::Formula f = Compile("always (not historically[0,2] (x < 0))");
  REQUIRE(f.VerdictBody() >= 0);
  CHECK(Offline(f, Trace(), f.VerdictBody()) == std::vector<double>{1, 3, 3, 3, 2});
  // After the flag rises, y is positive within 1 sample.
  const stl::Formula g = Compile("always ((flag > 0.5 and not once[1,1] flag > 0.5) implies eventually[0,1] y > 0)");
  CHECK(Offline(g, Trace(), g.VerdictBody()) == std::vector<double>{0.5, 2, 2, 2, 0.5});
  // Only an outermost unbounded always is the verdict body.
  CHECK(Compile("always[0,2] x > 0").VerdictBody() == -1);
  CHECK(Compile("not always x > 0").VerdictBody() == -1);
  CHECK(Compile("always[0, inf] x > 0").VerdictBody() >= 0);
}

TEST_CASE("stl: an undefined sample makes what depends on it undefined") {
  const std::vector<std::vector<double>> t = {{1, std::nan(""), 2, 3}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}};
  const stl::Formula f = Compile("always[0,1] x > 0");
  const std::vector<double> off = Offline(f, t, f.root);
  CHECK(std::isnan(off[0]));
  CHECK(std::isnan(off[1]));
  CHECK(off[2] == 2);
  CHECK(off[3] == 3);
}

TEST_CASE("stl: units of the robustness") {
  CHECK(stl::UnitOf(Compile("x > 0 and y < 1"), Signals()) == "m");
  CHECK(stl::UnitOf(Compile("x > 0 and count < 1"), Signals()) == "mixed");
  CHECK(stl::UnitOf(Compile("x > 0 or once[0,2] flag > 0.5"), Signals()) == "m");  // a flag says when
  CHECK(stl::UnitOf(Compile("flag > 0.5"), Signals()) == "1");
}

TEST_CASE("stl: parse errors name the column and what was expected") {
  CHECK(ErrorOf("always (x > 0") == "column 14: expected ')' to close the '(' at column 8, got the end of the formula");
  CHECK(ErrorOf("x == 0").rfind("column 3: expected '<', '<=', '>' or '>=' (no '==' on real-valued signals)", 0) == 0);
  CHECK(ErrorOf("x > 0 and").rfind("column 10: expected a signal, a number", 0) == 0);
  CHECK(ErrorOf("x > 0 y > 1").rfind("column 7: expected 'and', 'or', 'implies'", 0) == 0);
  CHECK(ErrorOf("x > y").rfind("column 5: expected a number or a named constant on one side", 0) == 0);
  CHECK(ErrorOf("x > lmit").rfind("column 5: unknown named constant 'lmit'", 0) == 0);
  CHECK(ErrorOf("always[0 0.1] x > 0").rfind("column 10: expected ','", 0) == 0);
  CHECK(ErrorOf("always[0,0.1 x > 0").rfind("column 14: expected ']'", 0) == 0);
  CHECK(ErrorOf("x >").rfind("column 4: expected a number or a named constant after '>'", 0) == 0);
}

TEST_CASE("stl: an unknown signal lists the available ones") {
  const std::string e = ErrorOf("always (zmp_margn > 0)");
  CHECK(e == "column 9: unknown signal 'zmp_margn'; available signals: x, y, flag, count; named constants: limit");
}

TEST_CASE("stl: bad bounds are refused: b < a, a < 0, finer than the control period, no tick") {
  CHECK(ErrorOf("always[0.5,0.2] x > 0") == "column 7: expected a bound [a, b] with b >= a, got [0.5, 0.2]");
  CHECK(ErrorOf("always[-0.1,0.2] x > 0").rfind("column 7: expected a bound [a, b] with a >= 0", 0) == 0);
  CHECK(ErrorOf("eventually[0,0.005] x > 0").rfind("column 1: the bound of eventually[0, 0.005] is finer than the control period 0.008 s", 0) == 0);
  CHECK(ErrorOf("x > 0 until[0.01,0.012] y > 0").rfind("column 7: the bound of until[0.01, 0.012] is finer", 0) == 0);
  CHECK(ErrorOf("once[0.004,0.004] x > 0").rfind("column 1: the bound of once[0.004, 0.004] holds no control tick", 0) == 0);
  // A single instant and windows of at least one period are fine; the window keeps the ticks inside.
  const stl::Formula f = Compile("historically[0,0.02] x > 0 and once[0.008,0.008] x > 0", 0.008);
  CHECK(f.nodes[1].a == 0);
  CHECK(f.nodes[1].b == 2);
  CHECK(f.nodes[3].a == 1);
  CHECK(f.nodes[3].b == 1);
}

TEST_CASE("stl: an unbounded future operator is refused online, the outermost always is not") {
  auto online_error = [](const std::string& text) -> std::string {
    try {
      stl::OnlineEvaluator ev(Compile(text, 0.008));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  CHECK(online_error("always (x > 0)").empty());
  CHECK(online_error("always eventually[0,0.4] x > 0").empty());
  CHECK(online_error("always eventually x > 0").rfind("column 8: 'eventually' without an upper bound needs the whole future", 0) == 0);
  CHECK(online_error("always (x > 0 until y > 0)").rfind("column 15: 'until' without an upper bound", 0) == 0);
  CHECK(online_error("always[0.8, inf] x > 0").rfind("column 1: 'always' without an upper bound", 0) == 0);
  CHECK(online_error("always (historically x > 0 and once y > 0)").empty());
  CHECK(!online_error("always historically x > 0 and once y > 0").empty());  // (always …) and (once …)
}

TEST_CASE("stl: the online output delay is the horizon of the evaluated formula") {
  CHECK(stl::OnlineEvaluator(Compile("always (x > 0)")).Delay() == 0);
  CHECK(stl::OnlineEvaluator(Compile("always eventually[1,3] x > 0")).Delay() == 3);
  CHECK(stl::OnlineEvaluator(Compile("always (eventually[0,2] (x > 0 until[0,1] y > 0) and historically[0,4] x > 0)")).Delay() == 3);
}

TEST_CASE("stl: a formula nested past the depth limit is refused, not recursed into") {
  const std::vector<stl::Signal> sig = {{"zmp_margin", "m"}};
  auto nested = [](const std::string& open, const std::string& close, int n) {
    std::string s;
    for (int i = 0; i < n; ++i) s += open;
    s += "zmp_margin > 0";
    for (int i = 0; i < n; ++i) s += close;
    return s;
  };
  CHECK_NOTHROW(stl::Parse(nested("not ", "", 150), sig));
  CHECK_NOTHROW(stl::Parse(nested("(", ")", 150), sig));
  CHECK_THROWS_WITH(stl::Parse(nested("not ", "", 5000), sig), Catch::Contains("nests operators more than 200 deep"));
  CHECK_THROWS_WITH(stl::Parse(nested("(", ")", 20000), sig), Catch::Contains("nests operators more than 200 deep"));
  CHECK_THROWS_AS(stl::Parse(nested("not ", "", 25000), sig), stl::SyntaxError);
  CHECK_THROWS_WITH(stl::Parse(nested("always[0, 1] ", "", 5000), sig), Catch::Contains("more than 200 deep"));
  std::string chain = "zmp_margin > 0";
  for (int i = 0; i < 2000; ++i) chain += " and zmp_margin > 0";
  CHECK_THROWS_WITH(stl::Parse(chain, sig), Catch::Contains("more than 200 deep"));
  std::string implies = "zmp_margin > 0";
  for (int i = 0; i < 2000; ++i) implies += " implies zmp_margin > 0";
  CHECK_THROWS_WITH(stl::Parse(implies, sig), Catch::Contains("more than 200 deep"));
  CHECK_THROWS_WITH(stl::Parse(std::string(70000, ' ') + "zmp_margin > 0", sig), Catch::Contains("at most 65536"));
}
