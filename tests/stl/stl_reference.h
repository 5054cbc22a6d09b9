#pragma once
// A naive evaluator of stl/stl.h's robustness, straight from the definitions of
// docs/requirements.md §2 (every window rescanned at every sample, O(n·window) per node): the
// oracle the offline and online evaluators are tested against. Independent of both.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "stl/stl.h"

namespace gaitproof::test {

inline double RefMin(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::numeric_limits<double>::quiet_NaN();
  return a < b ? a : b;
}
inline double RefMax(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::numeric_limits<double>::quiet_NaN();
  return a > b ? a : b;
}

/// Robustness of node `k` at every sample.
inline std::vector<double> ReferenceRobustness(const stl::Formula& f, int k,
                                               const std::vector<std::vector<double>>& signals) {
  using stl::Op;
  const double inf = std::numeric_limits<double>::infinity();
  const stl::Node& nd = f.node(k);
  const std::int64_t n = signals.empty() ? 0 : static_cast<std::int64_t>(signals[0].size());
  std::vector<double> out(static_cast<std::size_t>(n));
  std::vector<double> p, q;
  if (nd.lhs >= 0) p = ReferenceRobustness(f, nd.lhs, signals);
  if (nd.rhs >= 0) q = ReferenceRobustness(f, nd.rhs, signals);
  auto P = [&](std::int64_t i) { return p[static_cast<std::size_t>(i)]; };
  auto Q = [&](std::int64_t i) { return q[static_cast<std::size_t>(i)]; };
  // The window's absolute sample range for evaluation time i, cut at the trace's ends.
  auto range = [&](std::int64_t i, bool future, std::int64_t* lo, std::int64_t* hi) {
    const std::int64_t b = nd.b < 0 ? n : nd.b;
    if (future) { *lo = i + nd.a; *hi = std::min(i + b, n - 1); }
    else { *lo = std::max<std::int64_t>(0, i - b); *hi = i - nd.a; }
  };
  for (std::int64_t i = 0; i < n; ++i) {
    double r = 0.0;
    switch (nd.op) {
      case Op::kAtom: {
        const double x = signals[static_cast<std::size_t>(nd.signal)][static_cast<std::size_t>(i)];
        r = nd.greater ? x - nd.constant : nd.constant - x;
        break;
      }
      case Op::kNot: r = -P(i); break;
      case Op::kAnd: r = RefMin(P(i), Q(i)); break;
      case Op::kOr: r = RefMax(P(i), Q(i)); break;
      case Op::kImplies: r = RefMax(-P(i), Q(i)); break;
      case Op::kAlways: case Op::kEventually: case Op::kHistorically: case Op::kOnce: {
        const bool is_min = nd.op == Op::kAlways || nd.op == Op::kHistorically;
        const bool future = nd.op == Op::kAlways || nd.op == Op::kEventually;
        std::int64_t lo, hi;
        range(i, future, &lo, &hi);
        r = is_min ? inf : -inf;
        for (std::int64_t j = lo; j <= hi; ++j) r = is_min ? RefMin(r, P(j)) : RefMax(r, P(j));
        break;
      }
      case Op::kUntil: case Op::kSince: {
        const bool until = nd.op == Op::kUntil;
        std::int64_t lo, hi;
        range(i, until, &lo, &hi);
        r = -inf;
        for (std::int64_t t1 = lo; t1 <= hi; ++t1) {
          double phi_min = inf;  // over [i, t1) for until, (t1, i] for since
          if (until) { for (std::int64_t j = i; j < t1; ++j) phi_min = RefMin(phi_min, P(j)); }
          else { for (std::int64_t j = t1 + 1; j <= i; ++j) phi_min = RefMin(phi_min, P(j)); }
          r = RefMax(r, RefMin(Q(t1), phi_min));
        }
        break;
      }
    }
    out[static_cast<std::size_t>(i)] = r;
  }
  return out;
}

}  // namespace gaitproof::test
