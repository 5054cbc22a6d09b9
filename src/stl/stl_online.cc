#include "stl/stl_online.h"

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
  // Emit-less push of an operand's output followed by Pop (the queue's length unchanged).
  double PushPop(double v) {
    ++out_first;
    return out.PushPop(v);
  }
  // One input of a future window operator (always, eventually [a, b]): true, with the output in
  // *result, once the window of the sample consumed − b is complete.
  bool FutureInput(std::int64_t a, std::int64_t b, double v, double* result) {
    const std::int64_t j = consumed++;
    if (j >= a) window.Push(j, v);
    if (j < b) return false;
    const std::int64_t lo = j - b + a;
    window.Expire(lo);
    *result = window.Query(lo);
    return true;
  }
  // One input of a past operator (historically, once [a, b]); its output for the same sample.
  double PastInput(bool is_min, std::int64_t a, std::int64_t b, double v) {
    const std::int64_t j = consumed++;
    double ve = v;  // the operand a samples ago, when j >= a
    if (a > 0) {
      delayed.push_back(v);
      if (j < a) return is_min ? kInf : -kInf;
      ve = delayed.front();
      delayed.pop_front();
    }
    if (b < 0) {
      running = has_running ? (is_min ? Min(running, ve) : Max(running, ve)) : ve;
      has_running = true;
      return running;
    }
    if (a == b) return ve;  // a single instant: the window holds ve alone
    window.Push(j - a, ve);
    const std::int64_t lo = std::max<std::int64_t>(0, j - b);
    window.Expire(lo);
    return window.Query(lo);
  }
  // One (φ, ψ) input of until[a, b]: true, with the output in *result, once the window of the
  // sample consumed − b is complete.
  bool UntilInput(std::int64_t a, std::int64_t b, double phi, double psi, double* result) {
    const std::int64_t j = consumed++;
    if (a > 0) {
      window.Push(j, phi);
      if (j >= a - 1) {
        const std::int64_t lo = j - a + 1;
        window.Expire(lo);
        delayed.push_back(window.Query(lo));  // Φ[lo, lo + a)
      }
    }
    if (j >= a) until_far.Push(j, {phi, psi});
    if (j < b) return false;
    const std::int64_t i = j - b;
    until_far.Expire(i + a);
    const double u = until_far.Query().u;
    if (a > 0) {
      const double near = delayed.front();
      delayed.pop_front();
      *result = Min(near, u);
    } else {
      *result = u;
    }
    return true;
  }
  // One (φ, ψ) input of since[a, b]; its output for the same sample.
  double SinceInput(std::int64_t a, std::int64_t b, double phi, double psi) {
    const std::int64_t j = consumed++;
    double v;
    if (b < 0) {
      v = j == 0 ? psi : Max(psi, Min(phi, running));
      running = v;
    } else {
      since_far.Push(j, {phi, psi});
      since_far.Expire(j - (b - a));
      v = since_far.Query().u;
    }
    double near = kInf;
    if (a > 0) {
      window.Push(j, phi);
      const std::int64_t lo = std::max<std::int64_t>(0, j - a + 1);
      window.Expire(lo);
      near = window.Query(lo);
    }
    delayed.push_back(v);
    if (j - a < 0) return -kInf;
    const double far = delayed.front();  // V(j − a)
    delayed.pop_front();
    return a > 0 ? Min(near, far) : far;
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

// One node of the evaluated subtree, flattened for Push: its operands are steps before it.
struct OnlineEvaluator::Step {
  Op op{Op::kAtom};
  bool greater{true};      // atoms
  bool is_min{true};       // windows: always, historically
  bool lhs_queued{false};  // the operand's outputs wait in its stream's queue for the other operand
  bool rhs_queued{false};
  int signal{-1};
  int lhs{-1};             // step of the operand (φ of until/since, the left of and/or/implies)
  int rhs{-1};
  double constant{0.0};
  std::int64_t a{0};
  std::int64_t b{-1};
  Stream* s{nullptr};
  Stream* c{nullptr};      // the operands' streams
  Stream* d{nullptr};
};

// One step of program_ in the steady state, its kind chosen at construction.
enum class FastKind : std::uint8_t {
  kNot, kAnd, kOr, kImplies, kFutureMin, kFutureMax, kPastCopy, kPastDelay, kPastWinMin, kPastWinMax,
  kPastRunMin, kPastRunMax
};
struct OnlineEvaluator::Fast {
  FastKind kind{FastKind::kNot};
  bool lq{false};  // the operand's outputs wait in the operand stream's queue (Step::lhs_queued)
  bool rq{false};
  bool la{false};   // the operand is an atom, computed here from the signal (ls, lc, lg)
  bool ra{false};
  bool lg{true};
  bool rg{true};
  bool neg{false};  // the output negated: the step of a `not` over this one, folded in
  int ls{-1};
  int rs{-1};
  double lc{0.0};
  double rc{0.0};
  int lhs{-1};
  int rhs{-1};
  int dst{-1};      // the register of the output
  // A binary operator over this step's output (after neg) and another operand, folded in: the
  // other operand is an atom (pa: ps, pc, pg) or register po, through the queue of stream pqs
  // when it waits for this step (pq).
  FastKind post{FastKind::kNot};  // kNot: none; else kAnd, kOr, kImplies
  bool post_left{false};          // this step's output is the left operand
  bool pa{false};
  bool pg{true};
  bool pq{false};
  int ps{-1};
  int po{-1};
  double pc{0.0};
  Stream* pqs{nullptr};
  std::int64_t off{0};  // the operands' lag: the input of this push is for sample n_ − off
  std::int64_t a{0};
  std::int64_t b{-1};
  Stream* s{nullptr};
  Stream* c{nullptr};
  Stream* d{nullptr};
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

// What construction keeps between its steps: node k emits its output for sample i at the push
// of sample i + lag[k], one per push from then on (an operand with the shorter lag of the two
// waits in its queue); step_of[k] is its slot in value_; uses[k] counts its parents.
struct OnlineEvaluator::Build {
  std::vector<std::int64_t> lag;
  std::vector<int> step_of;
  std::vector<int> uses;
  int first_step{0};
  std::int64_t warm{0};   // pushes after which every node emits once per push
  bool steady_ok{true};   // the steady steps apply (a tree of steady operators)
};

OnlineEvaluator::OnlineEvaluator(const Formula& f) : f_(f) {
  GP_CHECK(f_.period_s > 0.0, "the online evaluator needs a discretised formula");
  const int body = f_.VerdictBody();
  top_ = body >= 0 ? body : f_.root;
  SelectNodes();
  delay_ = f_.Horizon(top_);
  MakeStreams();
  Build b;
  b.lag.assign(f_.nodes.size(), 0);
  b.step_of.assign(f_.nodes.size(), -1);
  b.uses.assign(f_.nodes.size(), 0);
  for (int k : order_) {
    const Node& n = f_.node(k);
    if (n.op != Op::kAtom) continue;
    b.step_of[static_cast<std::size_t>(k)] = static_cast<int>(atoms_.size());
    atoms_.push_back({n.signal, n.greater, n.constant, streams_[static_cast<std::size_t>(k)].get()});
  }
  b.first_step = static_cast<int>(atoms_.size());
  program_.reserve(order_.size());
  steady_program_.reserve(order_.size());
  for (int k : order_) {
    const Node& n = f_.node(k);
    if (n.lhs >= 0) ++b.uses[static_cast<std::size_t>(n.lhs)];
    if (n.rhs >= 0) ++b.uses[static_cast<std::size_t>(n.rhs)];
  }
  for (int k : order_)
    if (k != top_ && b.uses[static_cast<std::size_t>(k)] != 1) b.steady_ok = false;  // not a tree: general steps
  for (int k : order_)
    if (f_.node(k).op != Op::kAtom) AddStep(k, &b);
  GP_CHECK(b.lag[static_cast<std::size_t>(top_)] == delay_, "online evaluator: output lag differs from the horizon");
  // A formula that is one atom keeps the general Push (it has no steps).
  if (b.steady_ok && !program_.empty()) {
    warm_ = steady_warm_ = b.warm;
    runner_ = ChooseRunner(steady_program_);
  } else {
    steady_program_.clear();
  }
  value_.assign(atoms_.size() + program_.size(), 0.0);
  has_.assign(atoms_.size() + program_.size(), 0);
  for (std::size_t k = 0; k < atoms_.size(); ++k) has_[k] = 1;
  steady_data_ = steady_program_.data();
  steady_count_ = steady_program_.size();
  registers_ = value_.data();
}

void OnlineEvaluator::SelectNodes() {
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
}

void OnlineEvaluator::MakeStreams() {
  const auto queue = static_cast<std::size_t>(delay_ + 2);
  streams_.resize(f_.nodes.size());
  for (int k : order_) {
    const Node& n = f_.node(k);
    const std::size_t a = static_cast<std::size_t>(n.a);
    const std::size_t width = n.b >= 0 ? static_cast<std::size_t>(n.b - n.a + 1) : 1;
    std::size_t window_len = 0, far_len = 0, delayed_len = 0;  // 0: not used by this operator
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

void OnlineEvaluator::AddStep(int k, Build* b) {
  const Node& n = f_.node(k);
  Step st;
  st.op = n.op;
  st.greater = n.greater;
  st.is_min = n.op == Op::kAlways || n.op == Op::kHistorically;
  st.signal = n.signal;
  st.constant = n.constant;
  st.a = n.a;
  st.b = n.b;
  st.s = streams_[static_cast<std::size_t>(k)].get();
  std::int64_t l = 0;
  if (n.lhs >= 0) {
    st.lhs = b->step_of[static_cast<std::size_t>(n.lhs)];
    st.c = streams_[static_cast<std::size_t>(n.lhs)].get();
    l = b->lag[static_cast<std::size_t>(n.lhs)];
  }
  if (n.rhs >= 0) {
    st.rhs = b->step_of[static_cast<std::size_t>(n.rhs)];
    st.d = streams_[static_cast<std::size_t>(n.rhs)].get();
    const std::int64_t r = b->lag[static_cast<std::size_t>(n.rhs)];
    st.lhs_queued = l < r;
    st.rhs_queued = r < l;
    l = std::max(l, r);
  }
  AddSteadyStep(n, st, l, b);
  if (n.op == Op::kAlways || n.op == Op::kEventually || n.op == Op::kUntil) l += n.b;
  b->lag[static_cast<std::size_t>(k)] = l;
  b->step_of[static_cast<std::size_t>(k)] = b->first_step + static_cast<int>(program_.size());
  program_.push_back(st);
}

// The steady state of a step: its input for sample j = n_ − l arrives at every push, and j is
// past the step's start-up (the windows full, the delay lines primed).
void OnlineEvaluator::AddSteadyStep(const Node& n, const Step& st, std::int64_t l, Build* b) {
  Fast fs;
  fs.lq = st.lhs_queued;
  fs.rq = st.rhs_queued;
  fs.lhs = st.lhs;
  fs.rhs = st.rhs;
  fs.dst = b->first_step + static_cast<int>(program_.size());
  // An atom operand (used by this step alone) is computed in the step.
  if (n.lhs >= 0 && f_.node(n.lhs).op == Op::kAtom && b->uses[static_cast<std::size_t>(n.lhs)] == 1) {
    const Node& at = f_.node(n.lhs);
    fs.la = true;
    fs.ls = at.signal;
    fs.lc = at.constant;
    fs.lg = at.greater;
  }
  if (n.rhs >= 0 && f_.node(n.rhs).op == Op::kAtom && b->uses[static_cast<std::size_t>(n.rhs)] == 1) {
    const Node& at = f_.node(n.rhs);
    fs.ra = true;
    fs.rs = at.signal;
    fs.rc = at.constant;
    fs.rg = at.greater;
  }
  fs.off = l;
  fs.a = n.a;
  fs.b = n.b;
  fs.s = st.s;
  fs.c = st.c;
  fs.d = st.d;
  std::int64_t start = 0;  // smallest j with the steady behaviour
  if (!SteadyKind(n, &fs.kind, &start)) {
    b->steady_ok = false;
    return;
  }
  b->warm = std::max(b->warm, l + start);
  FoldSteadyStep(n, fs, *b);
}

bool OnlineEvaluator::SteadyKind(const Node& n, FastKind* kind, std::int64_t* start) {
  switch (n.op) {
    case Op::kNot: *kind = FastKind::kNot; return true;
    case Op::kAnd: *kind = FastKind::kAnd; return true;
    case Op::kOr: *kind = FastKind::kOr; return true;
    case Op::kImplies: *kind = FastKind::kImplies; return true;
    case Op::kAlways: case Op::kEventually:
      *kind = n.op == Op::kAlways ? FastKind::kFutureMin : FastKind::kFutureMax;
      *start = n.b;
      return true;
    case Op::kHistorically: case Op::kOnce: {
      const bool mn = n.op == Op::kHistorically;
      if (n.b < 0) {
        *kind = mn ? FastKind::kPastRunMin : FastKind::kPastRunMax;
        *start = n.a + 1;
      } else if (n.a == n.b) {
        *kind = n.a > 0 ? FastKind::kPastDelay : FastKind::kPastCopy;
        *start = n.a;
      } else {
        *kind = mn ? FastKind::kPastWinMin : FastKind::kPastWinMax;
        *start = n.b;
      }
      return true;
    }
    default: return false;  // until, since: always the general steps
  }
}

// Appends steady step `fs` of node `n` to steady_program_, or folds it into the last step.
void OnlineEvaluator::FoldSteadyStep(const Node& n, const Fast& fs, const Build& b) {
  // A `not` over a step used by it alone: that step negates its output into this register.
  Fast* child = nullptr;
  Fast* last = steady_program_.empty() ? nullptr : &steady_program_.back();
  const bool binary = n.op == Op::kAnd || n.op == Op::kOr || n.op == Op::kImplies;
  if (n.op == Op::kNot && !fs.la && b.uses[static_cast<std::size_t>(n.lhs)] == 1 && last &&
      last->dst == fs.lhs && !last->neg && last->post == FastKind::kNot)
    child = last;
  // A binary operator whose operand is the last step (not queued): folded into that step.
  bool fused = false;
  if (binary && last && last->post == FastKind::kNot) {
    const bool self_left = !fs.la && !fs.lq && last->dst == fs.lhs;
    const bool self_right = !self_left && !fs.ra && !fs.rq && last->dst == fs.rhs;
    if (self_left || self_right) {
      last->post = fs.kind;
      last->post_left = self_left;
      last->pa = self_left ? fs.ra : fs.la;
      last->ps = self_left ? fs.rs : fs.ls;
      last->pc = self_left ? fs.rc : fs.lc;
      last->pg = self_left ? fs.rg : fs.lg;
      last->po = self_left ? fs.rhs : fs.lhs;
      last->pq = self_left ? fs.rq : fs.lq;
      last->pqs = self_left ? fs.d : fs.c;
      last->dst = fs.dst;
      fused = true;
    }
  }
  if (child) {
    child->neg = true;
    child->dst = fs.dst;
  } else if (!fused) {
    steady_program_.push_back(fs);
  }
}

OnlineEvaluator::~OnlineEvaluator() = default;

void OnlineEvaluator::Reset() {
  n_ = 0;
  caught_ = 0;
  for (int k : order_) streams_[static_cast<std::size_t>(k)]->Clear();
}

bool OnlineEvaluator::PushGeneral(const double* values, double* result) {
  // The same operations in the same order as Run(false) after emitting the atoms, without the
  // queues that Run empties again within the push: every stream ends in the state Run leaves.
  ++n_;
  double* val = value_.data();
  char* has = has_.data();
  const std::size_t n_atoms = atoms_.size();
  for (std::size_t k = 0; k < n_atoms; ++k) {
    const Atom& at = atoms_[k];
    const double x = values[at.signal];
    val[k] = at.greater ? x - at.constant : at.constant - x;
    ++at.s->produced;
  }
  // A formula that is one atom: its output goes straight to the sink.
  if (program_.empty()) {
    ++atoms_[0].s->out_first;
    *result = val[0];
    return true;
  }
  const std::size_t count = n_atoms + program_.size();
  for (std::size_t k = n_atoms; k < count; ++k) {
    const Step& st = program_[k - n_atoms];
    Stream& s = *st.s;
    double out = 0.0;
    bool emit = false;
    switch (st.op) {
      case Op::kNot:
        if ((emit = has[st.lhs])) out = -val[st.lhs];
        break;
      case Op::kAlways: case Op::kEventually:
        if (has[st.lhs]) emit = s.FutureInput(st.a, st.b, val[st.lhs], &out);
        break;
      case Op::kHistorically: case Op::kOnce:
        if ((emit = has[st.lhs])) out = s.PastInput(st.is_min, st.a, st.b, val[st.lhs]);
        break;
      default: {
        if (st.lhs_queued && has[st.lhs]) st.c->out.push_back(val[st.lhs]);
        if (st.rhs_queued && has[st.rhs]) st.d->out.push_back(val[st.rhs]);
        if (!(st.lhs_queued ? st.c->Has() : has[st.lhs]) || !(st.rhs_queued ? st.d->Has() : has[st.rhs])) break;
        const double p = st.lhs_queued ? st.c->Pop() : val[st.lhs];
        const double q = st.rhs_queued ? st.d->Pop() : val[st.rhs];
        emit = true;
        switch (st.op) {
          case Op::kAnd: out = Min(p, q); break;
          case Op::kOr: out = Max(p, q); break;
          case Op::kImplies: out = Max(-p, q); break;
          case Op::kUntil: emit = s.UntilInput(st.a, st.b, p, q, &out); break;
          default: out = s.SinceInput(st.a, st.b, p, q); break;
        }
      }
    }
    has[k] = emit;
    if (emit) {
      val[k] = out;
      ++s.produced;
    }
  }
  // The last step is the evaluated node: its output goes straight to the sink.
  if (has[count - 1]) {
    ++program_.back().s->out_first;
    *result = val[count - 1];
    return true;
  }
  return false;
}

namespace {

using Fast = OnlineEvaluator::Fast;

// A steady step's kind and flags: read from the step (Dyn), or fixed at compile time (Fix) for
// the kernels of common formula shapes, where the tests of the flags disappear.
struct Dyn {
  explicit Dyn(const Fast& step) : f(step) {}
  const Fast& f;
  FastKind kind() const { return f.kind; }
  bool la() const { return f.la; }
  bool dl() const { return f.a > 0; }
  bool neg() const { return f.neg; }
  FastKind post() const { return f.post; }
  bool pl() const { return f.post_left; }
  bool pa() const { return f.pa; }
  bool pq() const { return f.pq; }
};
template <FastKind K, bool LA, bool DL, bool NEG, FastKind POST, bool PL, bool PA, bool PQ>
struct Fix {
  explicit Fix(const Fast&) {}
  static constexpr FastKind kind() { return K; }
  static constexpr bool la() { return LA; }
  static constexpr bool dl() { return DL; }
  static constexpr bool neg() { return NEG; }
  static constexpr FastKind post() { return POST; }
  static constexpr bool pl() { return PL; }
  static constexpr bool pa() { return PA; }
  static constexpr bool pq() { return PQ; }
};

inline double AtomValue(const double* values, int signal, bool greater, double constant) {
  const double x = values[signal];
  return greater ? x - constant : constant - x;
}

// One steady step: the operations of PushGeneral for a push at which the step emits, in the
// same order on the same values (the outputs are the same bit for bit,
// tests/stl/stl_steady_test.cc). `n`: the index of the sample pushed.
template <class T, bool kStore = true>
inline __attribute__((always_inline)) double SteadyStep(const Fast& f, std::int64_t n, const double* values,
                                                        double* val) {
  const T t(f);
  const double x = t.la() ? AtomValue(values, f.ls, f.lg, f.lc) : val[f.lhs];
  double v;
  switch (t.kind()) {
    case FastKind::kNot:
      v = -x;
      break;
    case FastKind::kAnd: case FastKind::kOr: case FastKind::kImplies: {
      double p = x;
      double q = f.ra ? AtomValue(values, f.rs, f.rg, f.rc) : val[f.rhs];
      if (f.lq) p = f.c->PushPop(p);
      if (f.rq) q = f.d->PushPop(q);
      v = t.kind() == FastKind::kAnd ? Min(p, q) : t.kind() == FastKind::kOr ? Max(p, q) : Max(-p, q);
      break;
    }
    case FastKind::kFutureMin: {
      const std::int64_t j = n - f.off;
      f.s->window.PushAs<true>(j, x);
      v = f.s->window.ExpireQueryAs<true>(j - f.b + f.a);
      break;
    }
    case FastKind::kFutureMax: {
      const std::int64_t j = n - f.off;
      f.s->window.PushAs<false>(j, x);
      v = f.s->window.ExpireQueryAs<false>(j - f.b + f.a);
      break;
    }
    case FastKind::kPastCopy:
      v = x;
      break;
    case FastKind::kPastDelay: {
      IndexedRing<double>& dl = f.s->delayed;
      v = dl.PushPop(x);
      break;
    }
    case FastKind::kPastWinMin: case FastKind::kPastWinMax: {
      const std::int64_t j = n - f.off;
      double ve = x;
      if (t.dl()) {
        IndexedRing<double>& dl = f.s->delayed;
        ve = dl.PushPop(x);
      }
      MonotoneWindow& w = f.s->window;
      if (t.kind() == FastKind::kPastWinMin) {
        w.PushAs<true>(j - f.a, ve);
        v = w.ExpireQueryAs<true>(j - f.b);
      } else {
        w.PushAs<false>(j - f.a, ve);
        v = w.ExpireQueryAs<false>(j - f.b);
      }
      break;
    }
    default: {  // kPastRunMin, kPastRunMax
      double ve = x;
      if (t.dl()) {
        IndexedRing<double>& dl = f.s->delayed;
        ve = dl.PushPop(x);
      }
      v = f.s->running = t.kind() == FastKind::kPastRunMin ? Min(f.s->running, ve) : Max(f.s->running, ve);
      break;
    }
  }
  if (t.neg()) v = -v;
  if (t.post() != FastKind::kNot) {
    double o = t.pa() ? AtomValue(values, f.ps, f.pg, f.pc) : val[f.po];
    if (t.pq()) {
      o = f.pqs->PushPop(o);
    }
    const double p = t.pl() ? v : o, q = t.pl() ? o : v;
    v = t.post() == FastKind::kAnd ? Min(p, q) : t.post() == FastKind::kOr ? Max(p, q) : Max(-p, q);
  }
  if (kStore) val[f.dst] = v;  // a kernel's last step returns its output instead
  return v;
}

double RunAny(const Fast* prog, std::size_t count, std::int64_t n, const double* values, double* val) {
  for (std::size_t k = 0; k < count; ++k) SteadyStep<Dyn>(prog[k], n, values, val);
  return val[prog[count - 1].dst];
}
template <class S1>
double Run1(const Fast* prog, std::size_t, std::int64_t n, const double* values, double* val) {
  return SteadyStep<S1, false>(prog[0], n, values, val);
}
template <class S1, class S2>
double Run2(const Fast* prog, std::size_t, std::int64_t n, const double* values, double* val) {
  SteadyStep<S1>(prog[0], n, values, val);
  return SteadyStep<S2, false>(prog[1], n, values, val);
}

// The kernels: a step signature, or two, and the runner compiled for it.
struct Sig {
  FastKind kind;
  bool la, dl, neg;
  FastKind post;
  bool pl, pa, pq;
};
template <FastKind K, bool LA, bool DL, bool NEG, FastKind POST, bool PL, bool PA, bool PQ>
constexpr Sig SigOf(Fix<K, LA, DL, NEG, POST, PL, PA, PQ>*) {
  return {K, LA, DL, NEG, POST, PL, PA, PQ};
}
bool Matches(const Fast& f, const Sig& s) {
  const bool windowed = s.kind == FastKind::kPastWinMin || s.kind == FastKind::kPastWinMax ||
                        s.kind == FastKind::kPastRunMin || s.kind == FastKind::kPastRunMax;
  if (f.kind != s.kind || f.la != s.la || f.neg != s.neg || f.post != s.post) return false;
  if (windowed && (f.a > 0) != s.dl) return false;
  if (s.post != FastKind::kNot && (f.post_left != s.pl || f.pa != s.pa || f.pq != s.pq)) return false;
  return true;
}
struct Kernel {
  int steps;
  Sig a, b;
  OnlineEvaluator::Runner run;
};
template <class S1>
Kernel K1() {
  return {1, SigOf(static_cast<S1*>(nullptr)), {}, &Run1<S1>};
}
template <class S1, class S2>
Kernel K2() {
  return {2, SigOf(static_cast<S1*>(nullptr)), SigOf(static_cast<S2*>(nullptr)), &Run2<S1, S2>};
}
constexpr FastKind kNone = FastKind::kNot;
// One windowed step over an atom, its output negated or not, and-ed or or-ed with an atom or not:
// `not historically[0,w] (x < c)`, `(not historically[0,w] (x < c)) and x >= d`, ...
template <FastKind K, bool NEG>
void AddWindowKernels(std::vector<Kernel>* k) {
  k->push_back(K1<Fix<K, true, false, NEG, kNone, false, false, false>>());
  k->push_back(K1<Fix<K, true, false, NEG, FastKind::kAnd, true, true, false>>());
  k->push_back(K1<Fix<K, true, false, NEG, FastKind::kOr, true, true, false>>());
}
const std::vector<Kernel>& Kernels() {
  static const std::vector<Kernel> kernels = [] {
    std::vector<Kernel> k;
    AddWindowKernels<FastKind::kPastWinMin, false>(&k);
    AddWindowKernels<FastKind::kPastWinMin, true>(&k);
    AddWindowKernels<FastKind::kPastWinMax, false>(&k);
    AddWindowKernels<FastKind::kPastWinMax, true>(&k);
    AddWindowKernels<FastKind::kFutureMin, false>(&k);
    AddWindowKernels<FastKind::kFutureMin, true>(&k);
    AddWindowKernels<FastKind::kFutureMax, false>(&k);
    AddWindowKernels<FastKind::kFutureMax, true>(&k);
    // A trigger and its response: `(x < c and once[d,d] x > e) implies eventually[0,w] y >= f`.
    k.push_back(K2<Fix<FastKind::kPastDelay, true, false, false, FastKind::kAnd, false, true, false>,
                   Fix<FastKind::kFutureMax, true, false, false, FastKind::kImplies, false, false, true>>());
    k.push_back(K2<Fix<FastKind::kPastDelay, true, false, false, FastKind::kAnd, true, true, false>,
                   Fix<FastKind::kFutureMax, true, false, false, FastKind::kImplies, false, false, true>>());
    return k;
  }();
  return kernels;
}

}  // namespace

OnlineEvaluator::Runner OnlineEvaluator::ChooseRunner(const std::vector<Fast>& program) {
  for (const Kernel& k : Kernels()) {
    if (static_cast<std::size_t>(k.steps) != program.size()) continue;
    if (!Matches(program[0], k.a)) continue;
    if (k.steps == 2 && !Matches(program[1], k.b)) continue;
    return k.run;
  }
  return &RunAny;
}

void OnlineEvaluator::CatchUp() {
  // Every stream of the evaluated subtree emitted (and every step consumed) once per steady
  // push; the evaluated node's outputs went out without its queue.
  const std::int64_t steady = n_ - std::max(warm_, caught_);
  caught_ = n_;
  if (steady <= 0) return;
  for (int k : order_) {
    Stream& s = *streams_[static_cast<std::size_t>(k)];
    s.produced += steady;
    if (f_.node(k).op != Op::kAtom && f_.node(k).op != Op::kNot && f_.node(k).op != Op::kAnd &&
        f_.node(k).op != Op::kOr && f_.node(k).op != Op::kImplies)
      s.consumed += steady;
  }
  streams_[static_cast<std::size_t>(top_)]->out_first += steady;
}

void OnlineEvaluator::Close(Sink sink, void* context) {
  CatchUp();
  Run(true, sink, context);
}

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
        double o;
        while (c->Has())
          if (s.FutureInput(n.a, n.b, c->Pop(), &o)) s.Emit(o);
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
        while (c->Has()) s.Emit(s.PastInput(is_min, n.a, n.b, c->Pop()));
        break;
      }
      case Op::kUntil: {
        while (c->Has() && d->Has()) {
          const double phi = c->Pop(), psi = d->Pop();
          double o;
          if (s.UntilInput(n.a, n.b, phi, psi, &o)) s.Emit(o);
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
          const double phi = c->Pop(), psi = d->Pop();
          s.Emit(s.SinceInput(n.a, n.b, phi, psi));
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
