// Offline = online = the naive reference (stl_reference.h) on random formulas over random
// traces with jumps, repeated values and undefined samples: every sub-formula's robustness at
// every sample, exactly (robustness is built from min, max, negation and one subtraction per
// atom, so any correct algorithm gives the same doubles).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "stl/stl.h"
#include "stl/stl_online.h"
#include "stl_reference.h"

using namespace gaitproof;

namespace {

const std::vector<stl::Signal>& Signals() {
  static const std::vector<stl::Signal> s = {{"x", "m"}, {"y", "m"}};
  return s;
}

bool Same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

class Generator {
 public:
  explicit Generator(std::uint64_t seed) : rng_(seed) {}
  int Uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }

  std::string Bound() {
    const int kind = Uniform(0, 5);
    if (kind == 0) return "";
    const int a = Uniform(0, 3);
    if (kind == 1) return "[" + std::to_string(a) + ", inf]";
    return "[" + std::to_string(a) + "," + std::to_string(a + Uniform(0, 4)) + "]";
  }
  std::string Atom() {
    static const char* cmp[] = {"<", "<=", ">", ">="};
    std::ostringstream os;
    os << (Uniform(0, 1) ? "x" : "y") << " " << cmp[Uniform(0, 3)] << " " << Uniform(-1, 1);
    return os.str();
  }
  std::string Formula(int depth) {
    if (depth == 0 || Uniform(0, 5) == 0) return Atom();
    switch (Uniform(0, 10)) {
      case 0: return "not (" + Formula(depth - 1) + ")";
      case 1: return "(" + Formula(depth - 1) + ") and (" + Formula(depth - 1) + ")";
      case 2: return "(" + Formula(depth - 1) + ") or (" + Formula(depth - 1) + ")";
      case 3: return "(" + Formula(depth - 1) + ") implies (" + Formula(depth - 1) + ")";
      case 4: return "always" + Bound() + " (" + Formula(depth - 1) + ")";
      case 5: return "eventually" + Bound() + " (" + Formula(depth - 1) + ")";
      case 6: return "historically" + Bound() + " (" + Formula(depth - 1) + ")";
      case 7: return "once" + Bound() + " (" + Formula(depth - 1) + ")";
      case 8: case 9: return "(" + Formula(depth - 1) + ") until" + Bound() + " (" + Formula(depth - 1) + ")";
      default: return "(" + Formula(depth - 1) + ") since" + Bound() + " (" + Formula(depth - 1) + ")";
    }
  }
  // Small integers (many equal values), jumps, and now and then an undefined sample.
  std::vector<std::vector<double>> Trace(int n) {
    std::vector<std::vector<double>> t(2, std::vector<double>(static_cast<std::size_t>(n)));
    for (auto& col : t) {
      int level = Uniform(-1, 1);
      for (auto& v : col) {
        const int r = Uniform(0, 29);
        if (r == 0) v = std::nan("");
        else if (r < 3) v = Uniform(-9, 9);          // a jump
        else {
          if (r < 8) level = Uniform(-2, 2);           // a step change that stays
          v = level;
        }
      }
    }
    return t;
  }

 private:
  std::mt19937_64 rng_;
};

struct Sink {
  std::vector<double> values;
  std::vector<std::int64_t> indices;
  static void Add(void* ctx, std::int64_t i, double v) {
    auto* s = static_cast<Sink*>(ctx);
    s->indices.push_back(i);
    s->values.push_back(v);
  }
};

Sink RunOnline(stl::OnlineEvaluator& ev, const std::vector<std::vector<double>>& t) {
  Sink s;
  ev.Reset();
  double row[2];
  for (std::size_t k = 0; k < t[0].size(); ++k) {
    row[0] = t[0][k];
    row[1] = t[1][k];
    ev.Push(row, &Sink::Add, &s);
  }
  ev.Close(&Sink::Add, &s);
  return s;
}

}  // namespace

TEST_CASE("stl: offline equals the reference and online on 100,000 random traces, every sub-formula") {
  Generator g(20261218);
  long traces = 0, online_traces = 0, refused = 0, mismatches = 0;
  for (int formula_no = 0; formula_no < 20000; ++formula_no) {
    const std::string text = g.Formula(g.Uniform(1, 4));
    // Half of the formulas as requirements: under an outermost always.
    const std::string full = g.Uniform(0, 1) ? "always (" + text + ")" : text;
    stl::Formula f = stl::Parse(full, Signals());
    stl::Discretise(f, 1.0);
    std::unique_ptr<stl::OnlineEvaluator> online;
    try {
      online = std::make_unique<stl::OnlineEvaluator>(f);
    } catch (const InputError&) {
      ++refused;
    }
    // Five traces per formula, through one online evaluator reused (Reset) for all of them.
    for (int rep = 0; rep < 5; ++rep) {
      const auto t = g.Trace(g.Uniform(1, 24));
      ++traces;
      const std::vector<const double*> cols = {t[0].data(), t[1].data()};
      const auto off = stl::EvaluateOffline(f, cols, t[0].size());
      for (std::size_t k = 0; k < f.nodes.size(); ++k) {
        const auto ref = test::ReferenceRobustness(f, static_cast<int>(k), t);
        for (std::size_t i = 0; i < ref.size(); ++i)
          if (!Same(ref[i], off[k][i])) {
            ++mismatches;
            if (mismatches < 5) {
              INFO(full << " node " << k << " sample " << i << ": reference " << ref[i] << ", offline " << off[k][i]);
              CHECK(false);
            }
          }
      }
      if (!online) continue;
      ++online_traces;
      const Sink on = RunOnline(*online, t);
      const auto& expected = off[static_cast<std::size_t>(online->Evaluated())];
      bool ok = on.values.size() == expected.size();
      for (std::size_t i = 0; ok && i < expected.size(); ++i)
        ok = on.indices[i] == static_cast<std::int64_t>(i) && Same(on.values[i], expected[i]);
      if (!ok) {
        ++mismatches;
        if (mismatches < 5) {
          INFO(full << ": online differs from offline on a trace of " << t[0].size() << " samples");
          CHECK(false);
        }
      }
    }
  }
  INFO("traces " << traces << ", online " << online_traces << ", refused online " << refused);
  CHECK(traces == 100000);
  CHECK(online_traces > 50000);
  CHECK(refused > 1000);
  CHECK(mismatches == 0);
}

TEST_CASE("stl: repeated online evaluation of one trace gives the same robustness") {
  Generator g(7);
  stl::Formula f = stl::Parse("always ((x > 0 until[0,3] y > 0) and historically[1,2] (y < 1 since[0,2] x > 0))", Signals());
  stl::Discretise(f, 1.0);
  stl::OnlineEvaluator ev(f);
  const auto t1 = g.Trace(40), t2 = g.Trace(17);
  const Sink a = RunOnline(ev, t1);
  RunOnline(ev, t2);
  const Sink b = RunOnline(ev, t1);
  REQUIRE(a.values.size() == 40);
  for (std::size_t i = 0; i < a.values.size(); ++i) CHECK(Same(a.values[i], b.values[i]));
}

TEST_CASE("stl: a sub-formula keeps its robustness inside a larger formula") {
  // ρ(φ and φ) = ρ(φ or φ) = ρ(not not φ) = ρ(φ), sample by sample, with φ containing until.
  Generator g(11);
  const std::string phi = "(x > 0 until[1,3] y >= 1)";
  for (int rep = 0; rep < 200; ++rep) {
    const auto t = g.Trace(g.Uniform(1, 30));
    const std::vector<const double*> cols = {t[0].data(), t[1].data()};
    std::vector<double> base;
    for (const std::string& text : {phi, phi + " and " + phi, phi + " or " + phi, "not not " + phi,
                                    "(" + phi + ") and (x < 100)"}) {
      stl::Formula f = stl::Parse(text, Signals());
      stl::Discretise(f, 1.0);
      const auto r = stl::EvaluateOffline(f, cols, t[0].size())[static_cast<std::size_t>(f.root)];
      if (base.empty()) { base = r; continue; }
      for (std::size_t i = 0; i < r.size(); ++i)
        if (!std::isnan(t[0][i])) CHECK(Same(r[i], base[i]));
    }
  }
}
