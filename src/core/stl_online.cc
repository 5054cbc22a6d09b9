#include "core/stl_online.h"

#include <algorithm>

namespace gaitproof::stl {

struct OnlineEvaluator::Stream {
  IndexedRing<double> out;        // emitted, not yet consumed by the parent
  std::int64_t out_first{0};      // index of out.front()
  std::int64_t produced{0};       // outputs emitted so far
  std::int64_t consumed{0};       // inputs consumed so far
  MonotoneWindow window;          // windowed min/max; the near part of until/since
  TwoStackWindow<UntilSeg, UntilSeg> until_far;
  TwoStackWindow<SinceSeg, SinceSeg> since_far;
  IndexedRing<double> delayed;    // past operators: operand values a samples old; until: Φ[i, i+a); since: V
  double running{0.0};            // unbounded past aggregates
  bool has_running{false};

  Stream(std::size_t queue, bool is_min, std::size_t window_len, std::size_t far_len, std::size_t delayed_len)
      : out(queue), window(is_min, window_len), until_far(far_len), since_far(far_len), delayed(delayed_len) {}

  void Emit(double v) {
    out.push_back(v);
    ++produced;
  }
  bool Has() const { return !out.empty(); }
  double Pop() {
    const double v = out.front();
    out.pop_front();
    ++out_first;
    return v;
  }
  void Clear() {
    out.Clear();
    out_first = produced = consumed = 0;
    window.Reset();
    until_far.Reset();
    since_far.Reset();
    delayed.Clear();
    running = 0.0;
    has_running = false;
  }
};

namespace {
const char* Name(Op op) {
  switch (op) {
    case Op::kAlways: return "always";
    case Op::kEventually: return "eventually";
    default: return "until";
  }
}
}  // namespace

OnlineEvaluator::OnlineEvaluator(const Formula& f) : f_(f) {
  GP_CHECK(f_.period_s > 0.0, "the online evaluator needs a discretised formula");
  const int body = f_.VerdictBody();
  top_ = body >= 0 ? body : f_.root;
  // The evaluated subtree, children first (nodes are stored children first).
  std::vector<bool> in(f_.nodes.size(), false);
  in[static_cast<std::size_t>(top_)] = true;
  for (int k = top_; k >= 0; --k) {
    if (!in[static_cast<std::size_t>(k)]) continue;
    const Node& n = f_.node(k);
    if (n.lhs >= 0) in[static_cast<std::size_t>(n.lhs)] = true;
    if (n.rhs >= 0) in[static_cast<std::size_t>(n.rhs)] = true;
  }
  for (int k = 0; k <= top_; ++k) {
    if (!in[static_cast<std::size_t>(k)]) continue;
    const Node& n = f_.node(k);
    if ((n.op == Op::kAlways || n.op == Op::kEventually || n.op == Op::kUntil) && n.b < 0)
      throw SyntaxError(n.column, std::string("'") + Name(n.op) +
                                      "' without an upper bound needs the whole future and cannot be evaluated online: "
                                      "expected a bound [a, b] (only an outermost 'always' may be unbounded)");
    order_.push_back(k);
  }
  delay_ = f_.Horizon(top_);
  const auto queue = static_cast<std::size_t>(delay_ + 2);
  streams_.resize(f_.nodes.size());
  for (int k : order_) {
    const Node& n = f_.node(k);
    const std::size_t a = static_cast<std::size_t>(n.a);
    const std::size_t width = n.b >= 0 ? static_cast<std::size_t>(n.b - n.a + 1) : 1;
    std::size_t window_len = 1, far_len = 1, delayed_len = 1;
    bool is_min = true;
    switch (n.op) {
      case Op::kAlways: case Op::kEventually:
        window_len = width;
        is_min = n.op == Op::kAlways;
        break;
      case Op::kHistorically: case Op::kOnce:
        window_len = width;
        delayed_len = a + 1;
        is_min = n.op == Op::kHistorically;
        break;
      case Op::kUntil:
        window_len = std::max<std::size_t>(a, 1);
        far_len = width;
        delayed_len = width + 2;
        break;
      case Op::kSince:
        window_len = std::max<std::size_t>(a, 1);
        far_len = width;
        delayed_len = a + 1;
        break;
      default: break;
    }
    streams_[static_cast<std::size_t>(k)] = std::make_unique<Stream>(queue, is_min, window_len, far_len, delayed_len);
  }
}

OnlineEvaluator::~OnlineEvaluator() = default;

void OnlineEvaluator::Reset() {
  n_ = 0;
  for (int k : order_) streams_[static_cast<std::size_t>(k)]->Clear();
}

void OnlineEvaluator::Push(const double* values, Sink sink, void* context) {
  for (int k : order_) {
    const Node& n = f_.node(k);
    if (n.op != Op::kAtom) continue;
    const double x = values[n.signal];
    streams_[static_cast<std::size_t>(k)]->Emit(n.greater ? x - n.constant : n.constant - x);
  }
  ++n_;
  Run(false, sink, context);
}

void OnlineEvaluator::Close(Sink sink, void* context) { Run(true, sink, context); }

void OnlineEvaluator::Run(bool closing, Sink sink, void* context) {
  const std::int64_t N = n_;
  for (int k : order_) {
    const Node& n = f_.node(k);
    Stream& s = *streams_[static_cast<std::size_t>(k)];
    Stream* c = n.lhs >= 0 ? streams_[static_cast<std::size_t>(n.lhs)].get() : nullptr;
    Stream* d = n.rhs >= 0 ? streams_[static_cast<std::size_t>(n.rhs)].get() : nullptr;
    switch (n.op) {
      case Op::kAtom:
        break;
      case Op::kNot:
        while (c->Has()) s.Emit(-c->Pop());
        break;
      case Op::kAnd: case Op::kOr: case Op::kImplies:
        while (c->Has() && d->Has()) {
          const double p = c->Pop(), q = d->Pop();
          s.Emit(n.op == Op::kAnd ? Min(p, q) : n.op == Op::kOr ? Max(p, q) : Max(-p, q));
        }
        break;
      case Op::kAlways: case Op::kEventually: {
        const bool is_min = n.op == Op::kAlways;
        while (c->Has()) {
          const std::int64_t j = s.consumed++;
          const double v = c->Pop();
          if (j >= n.a) s.window.Push(j, v);
          if (j >= n.b) {
            const std::int64_t lo = j - n.b + n.a;
            s.window.Expire(lo);
            s.Emit(s.window.Query(lo));
          }
        }
        if (closing) {
          for (std::int64_t i = s.produced; i < N; ++i) {
            const std::int64_t lo = i + n.a;
            if (lo > N - 1) {
              s.Emit(is_min ? kInf : -kInf);
            } else {
              s.window.Expire(lo);
              s.Emit(s.window.Query(lo));
            }
          }
        }
        break;
      }
      case Op::kHistorically: case Op::kOnce: {
        const bool is_min = n.op == Op::kHistorically;
        const double identity = is_min ? kInf : -kInf;
        while (c->Has()) {
          const std::int64_t j = s.consumed++;
          s.delayed.push_back(c->Pop());
          if (static_cast<std::int64_t>(s.delayed.size()) > n.a) {
            const double ve = s.delayed.front();
            s.delayed.pop_front();
            if (n.b < 0) {
              s.running = s.has_running ? (is_min ? Min(s.running, ve) : Max(s.running, ve)) : ve;
              s.has_running = true;
            } else {
              s.window.Push(j - n.a, ve);
            }
          }
          if (j - n.a < 0) {
            s.Emit(identity);
          } else if (n.b < 0) {
            s.Emit(s.running);
          } else {
            const std::int64_t lo = std::max<std::int64_t>(0, j - n.b);
            s.window.Expire(lo);
            s.Emit(s.window.Query(lo));
          }
        }
        break;
      }
      case Op::kUntil: {
        while (c->Has() && d->Has()) {
          const std::int64_t j = s.consumed++;
          const double phi = c->Pop(), psi = d->Pop();
          if (n.a > 0) {
            s.window.Push(j, phi);
            if (j >= n.a - 1) {
              const std::int64_t lo = j - n.a + 1;
              s.window.Expire(lo);
              s.delayed.push_back(s.window.Query(lo));  // Φ[lo, lo + a)
            }
          }
          if (j >= n.a) s.until_far.Push(j, {phi, psi});
          if (j >= n.b) {
            const std::int64_t i = j - n.b;
            s.until_far.Expire(i + n.a);
            const double u = s.until_far.Query().u;
            if (n.a > 0) {
              const double near = s.delayed.front();
              s.delayed.pop_front();
              s.Emit(Min(near, u));
            } else {
              s.Emit(u);
            }
          }
        }
        if (closing) {
          for (std::int64_t i = s.produced; i < N; ++i) {
            double near = kInf;
            if (n.a > 0 && !s.delayed.empty()) {  // Φ[i, i+a) exists when i + a <= N
              near = s.delayed.front();
              s.delayed.pop_front();
            }
            if (i + n.a > N - 1) {
              s.Emit(-kInf);
              continue;
            }
            s.until_far.Expire(i + n.a);
            const double u = s.until_far.Query().u;
            s.Emit(n.a > 0 ? Min(near, u) : u);
          }
        }
        break;
      }
      case Op::kSince: {
        while (c->Has() && d->Has()) {
          const std::int64_t j = s.consumed++;
          const double phi = c->Pop(), psi = d->Pop();
          double v;
          if (n.b < 0) {
            v = j == 0 ? psi : Max(psi, Min(phi, s.running));
            s.running = v;
          } else {
            s.since_far.Push(j, {phi, psi});
            s.since_far.Expire(j - (n.b - n.a));
            v = s.since_far.Query().u;
          }
          double near = kInf;
          if (n.a > 0) {
            s.window.Push(j, phi);
            const std::int64_t lo = std::max<std::int64_t>(0, j - n.a + 1);
            s.window.Expire(lo);
            near = s.window.Query(lo);
          }
          s.delayed.push_back(v);
          if (j - n.a < 0) {
            s.Emit(-kInf);
            continue;
          }
          const double far = s.delayed.front();  // V(j − a)
          s.delayed.pop_front();
          s.Emit(n.a > 0 ? Min(near, far) : far);
        }
        break;
      }
    }
  }
  Stream& top = *streams_[static_cast<std::size_t>(top_)];
  while (top.Has()) {
    const std::int64_t i = top.out_first;
    const double v = top.Pop();
    sink(context, i, v);
  }
}

}  // namespace gaitproof::stl
