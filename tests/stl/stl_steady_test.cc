// The online evaluator's steady-state steps (every node past its start-up) against its general
// steps, bit for bit: the same outputs at the same indices, while pushing and at Close, on
// random formulas and on the shipped formula shapes over long random traces with jumps, ties
// (signed zeros among them) and undefined samples.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "stl/stl.h"
#include "stl/stl_online.h"

using namespace gaitproof;

namespace {

const std::vector<stl::Signal>& Signals() {
  static const std::vector<stl::Signal> s = {{"x", "m"}, {"y", "m"}, {"z", "flag"}};
  return s;
}

std::uint64_t Bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

class Generator {
 public:
  explicit Generator(std::uint64_t seed) : rng_(seed) {}
  int Uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }

  std::string Bound() {
    const int kind = Uniform(0, 6);
    if (kind == 0) return "";
    const int a = Uniform(0, 1) ? 0 : Uniform(0, 6);
    if (kind == 1) return "[" + std::to_string(a) + ", inf]";
    if (kind == 2) return "[" + std::to_string(a) + "," + std::to_string(a) + "]";
    return "[" + std::to_string(a) + "," + std::to_string(a + Uniform(1, 40)) + "]";
  }
  std::string Atom() {
    static const char* cmp[] = {"<", "<=", ">", ">="};
    static const char* sig[] = {"x", "y", "z"};
    return std::string(sig[Uniform(0, 2)]) + " " + cmp[Uniform(0, 3)] + " " + std::to_string(Uniform(-1, 1));
  }
  // No until or since: formulas with one of them keep the general steps throughout.
  std::string Formula(int depth) {
    if (depth == 0 || Uniform(0, 5) == 0) return Atom();
    switch (Uniform(0, 8)) {
      case 0: return "not (" + Formula(depth - 1) + ")";
      case 1: return "(" + Formula(depth - 1) + ") and (" + Formula(depth - 1) + ")";
      case 2: return "(" + Formula(depth - 1) + ") or (" + Formula(depth - 1) + ")";
      case 3: return "(" + Formula(depth - 1) + ") implies (" + Formula(depth - 1) + ")";
      case 4: return "always" + Bound() + " (" + Formula(depth - 1) + ")";
      case 5: return "eventually" + Bound() + " (" + Formula(depth - 1) + ")";
      case 6: return "historically" + Bound() + " (" + Formula(depth - 1) + ")";
      case 7: return "once" + Bound() + " (" + Formula(depth - 1) + ")";
      default: return "not historically" + Bound() + " (" + Atom() + ")";
    }
  }
  // Small integers and signed zeros (many ties), jumps, steps that stay, undefined samples.
  std::vector<double> Trace(int n) {
    std::vector<double> t(static_cast<std::size_t>(n) * 3);
    for (int s = 0; s < 3; ++s) {
      double level = Uniform(-1, 1);
      for (int k = 0; k < n; ++k) {
        const int r = Uniform(0, 59);
        double v;
        if (r == 0) v = std::nan("");
        else if (r < 3) v = Uniform(-9, 9);  // a jump
        else if (r < 5) v = Uniform(0, 1) ? 0.0 : -0.0;
        else {
          if (r < 9) level = Uniform(0, 3) == 0 ? -0.0 : Uniform(-2, 2);
          v = level;
        }
        t[static_cast<std::size_t>(k) * 3 + static_cast<std::size_t>(s)] = v;
      }
    }
    return t;
  }

 private:
  std::mt19937_64 rng_;
};

struct Out {
  std::vector<std::int64_t> index;
  std::vector<std::uint64_t> bits;
  static void Add(void* ctx, std::int64_t i, double v) {
    auto* o = static_cast<Out*>(ctx);
    o->index.push_back(i);
    o->bits.push_back(Bits(v));
  }
};

// Runs the trace through `ev`; `steady_pushes` counts the pushes made in the steady state.
Out Run(stl::OnlineEvaluator& ev, const std::vector<double>& t, long* steady_pushes) {
  Out o;
  ev.Reset();
  for (std::size_t k = 0; k + 2 < t.size(); k += 3) {
    if (ev.Steady()) ++*steady_pushes;
    double v;
    if (ev.Push(&t[k], &v)) Out::Add(&o, ev.Samples() - 1 - ev.Delay(), v);
  }
  ev.Close(&Out::Add, &o);
  return o;
}

}  // namespace

TEST_CASE("stl: the steady-state steps give the general steps' outputs bit for bit on random traces") {
  Generator g(20261219);
  long samples = 0, steady = 0, mismatches = 0, formulas = 0;
  std::vector<std::string> texts = {
      // The shipped formulas' bodies (spec/requirements/walking_gtx3.yaml), windows in samples.
      "always (not historically[0,12] (x < 0))",
      "always ((not historically[0,100] (y < 0)) and y >= -1)",
      "always ((z < 0.5 and once[2,2] z > 0.5) implies eventually[0,200] y >= 0)",
      // The kernels of those shapes, with short windows (more ties and signed zeros reach the
      // output) and their variants.
      "always (not historically[0,3] (x < 0))",
      "always ((not historically[0,4] (y < 0)) and y >= -1)",
      "always ((not once[0,4] (y <= 0)) or y > 0)",
      "always (historically[0,2] (x >= 0) and x < 1)",
      "always (not eventually[0,3] (x > 0))",
      "always (always[0,2] (y <= 0) or x >= 0)",
      "always ((z < 0.5 and once[2,2] z > 0.5) implies eventually[0,3] y >= 0)",
      "always ((x < 0 and once[1,1] y > 0) implies eventually[0,2] x >= 0)",
      "always ((once[3,3] x > 0 and y <= 0) implies eventually[0,4] y > 0)",
  };
  for (int i = 0; i < 3000; ++i) {
    const std::string body = g.Formula(g.Uniform(1, 4));
    texts.push_back(g.Uniform(0, 1) ? "always (" + body + ")" : body);
  }
  for (const std::string& text : texts) {
    stl::Formula f = stl::Parse(text, Signals());
    stl::Discretise(f, 1.0);
    std::unique_ptr<stl::OnlineEvaluator> fast, general;
    try {
      fast = std::make_unique<stl::OnlineEvaluator>(f);
      general = std::make_unique<stl::OnlineEvaluator>(f);
    } catch (const InputError&) {
      continue;  // an unbounded future operator inside
    }
    ++formulas;
    general->UseSteadyState(false);
    const int reps = formulas <= 12 ? 40 : 2;
    for (int rep = 0; rep < reps; ++rep) {
      const auto t = g.Trace(g.Uniform(1, formulas <= 12 ? 2000 : 120));
      samples += static_cast<long>(t.size() / 3);
      long unused = 0;
      const Out a = Run(*fast, t, &steady);
      const Out b = Run(*general, t, &unused);
      CHECK(unused == 0);
      if (a.index != b.index || a.bits != b.bits) {
        ++mismatches;
        if (mismatches < 5) {
          INFO(text << ": steady differs from general on a trace of " << t.size() / 3 << " samples");
          CHECK(false);
        }
      }
      CHECK(static_cast<std::int64_t>(a.index.size()) == static_cast<std::int64_t>(t.size() / 3));
    }
  }
  INFO("formulas " << formulas << ", samples " << samples << ", steady pushes " << steady);
  CHECK(samples >= 100000);
  CHECK(steady >= samples / 2);
  CHECK(mismatches == 0);
}
