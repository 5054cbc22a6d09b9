#include "stl/stl.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

#include "stl/stl_window.h"

namespace gaitproof::stl {
namespace {

enum class Tok { kIdent, kNumber, kLParen, kRParen, kLBracket, kRBracket, kComma, kCmp, kEnd, kBad };

struct Token {
  Tok kind{Tok::kEnd};
  std::string text;
  double number{0.0};
  int column{1};
};

bool IsIdentStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool IsIdentChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; }

std::vector<Token> Tokenise(const std::string& s) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (std::isspace(static_cast<unsigned char>(c))) { ++i; continue; }
    Token t;
    t.column = static_cast<int>(i) + 1;
    if (IsIdentStart(c)) {
      std::size_t j = i;
      while (j < s.size() && IsIdentChar(s[j])) ++j;
      t.kind = Tok::kIdent;
      t.text = s.substr(i, j - i);
      i = j;
    } else if (std::isdigit(static_cast<unsigned char>(c)) || (c == '.' && i + 1 < s.size() &&
                                                              std::isdigit(static_cast<unsigned char>(s[i + 1])))) {
      const char* begin = s.c_str() + i;
      char* end = nullptr;
      t.number = std::strtod(begin, &end);
      std::size_t used = static_cast<std::size_t>(end - begin);
      // A number runs into an identifier ("1x"): not a number.
      if (i + used < s.size() && IsIdentStart(s[i + used])) {
        std::size_t j = i + used;
        while (j < s.size() && IsIdentChar(s[j])) ++j;
        used = j - i;
        t.kind = Tok::kBad;
      } else {
        t.kind = Tok::kNumber;
      }
      t.text = s.substr(i, used);
      i += used;
    } else if (c == '(' || c == ')' || c == '[' || c == ']' || c == ',') {
      t.kind = c == '(' ? Tok::kLParen : c == ')' ? Tok::kRParen : c == '[' ? Tok::kLBracket
             : c == ']' ? Tok::kRBracket : Tok::kComma;
      t.text = std::string(1, c);
      ++i;
    } else if (c == '<' || c == '>' || c == '=' || c == '!') {
      std::size_t j = i + 1;
      if (j < s.size() && s[j] == '=') ++j;
      t.kind = Tok::kCmp;
      t.text = s.substr(i, j - i);
      i = j;
    } else if (c == '-' || c == '+') {
      // A sign belongs to the number after it.
      t.kind = Tok::kBad;
      t.text = std::string(1, c);
      std::size_t j = i + 1;
      while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      if (j < s.size() && (std::isdigit(static_cast<unsigned char>(s[j])) || s[j] == '.')) {
        const char* begin = s.c_str() + j;
        char* end = nullptr;
        const double v = std::strtod(begin, &end);
        if (end != begin) {
          t.kind = Tok::kNumber;
          t.number = c == '-' ? -v : v;
          t.text = s.substr(i, static_cast<std::size_t>(end - s.c_str()) - i);
          i = static_cast<std::size_t>(end - s.c_str());
          out.push_back(t);
          continue;
        }
      }
      ++i;
    } else {
      t.kind = Tok::kBad;
      t.text = std::string(1, c);
      ++i;
    }
    out.push_back(t);
  }
  Token end;
  end.kind = Tok::kEnd;
  end.column = static_cast<int>(s.size()) + 1;
  out.push_back(end);
  return out;
}

const std::set<std::string>& Keywords() {
  static const std::set<std::string> k = {"always", "eventually", "historically", "once", "until",
                                          "since", "and", "or", "not", "implies", "inf"};
  return k;
}

std::string Describe(const Token& t) {
  if (t.kind == Tok::kEnd) return "the end of the formula";
  return "'" + t.text + "'";
}

std::string FormatNumber(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

class Parser {
 public:
  Parser(const std::string& text, const std::vector<Signal>& signals, const std::map<std::string, double>& constants)
      : toks_(Tokenise(text)), signals_(signals), constants_(constants) {
    f_.text = text;
  }

  Formula Run() {
    f_.root = Implies();
    if (Peek().kind != Tok::kEnd)
      Fail(Peek(), "expected 'and', 'or', 'implies', 'until', 'since' or the end of the formula, got " +
                       Describe(Peek()));
    return std::move(f_);
  }

 private:
  const Token& Peek() const { return toks_[pos_]; }
  const Token& Next() { return toks_[pos_++]; }
  bool IsWord(const char* w) const { return Peek().kind == Tok::kIdent && Peek().text == w; }
  [[noreturn]] void Fail(const Token& t, const std::string& what) const { throw SyntaxError(t.column, what); }

  /// Counts one level of the parser's recursion (a prefix operator, a parenthesis, an
  /// `implies`), refusing the formula past kMaxFormulaDepth before the stack can run out.
  class Level {
   public:
    Level(Parser& p, const Token& t) : p_(p) {
      if (++p_.level_ > kMaxFormulaDepth) p_.TooDeep(t);
    }
    ~Level() { --p_.level_; }
    Level(const Level&) = delete;
    Level& operator=(const Level&) = delete;

   private:
    Parser& p_;
  };
  [[noreturn]] void TooDeep(const Token& t) const {
    Fail(t, "the formula nests operators more than " + std::to_string(kMaxFormulaDepth) + " deep");
  }

  /// Adds a node; a tree deeper than kMaxFormulaDepth (a long chain of `and`, say) is refused,
  /// as every later walk of it recurses once per level.
  int Add(Node n) {
    int d = 1;
    if (n.lhs >= 0) d = std::max(d, 1 + depth_[static_cast<std::size_t>(n.lhs)]);
    if (n.rhs >= 0) d = std::max(d, 1 + depth_[static_cast<std::size_t>(n.rhs)]);
    if (d > kMaxFormulaDepth) throw SyntaxError(n.column, "the formula nests operators more than " +
                                                             std::to_string(kMaxFormulaDepth) + " deep");
    f_.nodes.push_back(n);
    depth_.push_back(d);
    return static_cast<int>(f_.nodes.size()) - 1;
  }

  int Implies() {
    const int lhs = Or();
    if (IsWord("implies")) {
      const Token& op = Next();
      const Level level(*this, op);
      const int rhs = Implies();
      Node n;
      n.op = Op::kImplies;
      n.lhs = lhs;
      n.rhs = rhs;
      n.column = op.column;
      return Add(n);
    }
    return lhs;
  }
  int Or() {
    int lhs = And();
    while (IsWord("or")) {
      const Token& op = Next();
      const int rhs = And();
      Node n;
      n.op = Op::kOr;
      n.lhs = lhs;
      n.rhs = rhs;
      n.column = op.column;
      lhs = Add(n);
    }
    return lhs;
  }
  int And() {
    int lhs = Until();
    while (IsWord("and")) {
      const Token& op = Next();
      const int rhs = Until();
      Node n;
      n.op = Op::kAnd;
      n.lhs = lhs;
      n.rhs = rhs;
      n.column = op.column;
      lhs = Add(n);
    }
    return lhs;
  }
  int Until() {
    int lhs = Unary();
    while (IsWord("until") || IsWord("since")) {
      const Token& op = Next();
      Node n;
      n.op = op.text == "until" ? Op::kUntil : Op::kSince;
      n.column = op.column;
      Bound(&n);
      n.lhs = lhs;
      n.rhs = Unary();
      lhs = Add(n);
    }
    return lhs;
  }
  int Unary() {
    const Token& t = Peek();
    if (t.kind == Tok::kIdent) {
      Op op = Op::kAtom;
      if (t.text == "not") op = Op::kNot;
      else if (t.text == "always") op = Op::kAlways;
      else if (t.text == "eventually") op = Op::kEventually;
      else if (t.text == "historically") op = Op::kHistorically;
      else if (t.text == "once") op = Op::kOnce;
      if (op != Op::kAtom) {
        const Level level(*this, t);
        Next();
        Node n;
        n.op = op;
        n.column = t.column;
        if (op != Op::kNot) Bound(&n);
        n.lhs = Unary();
        return Add(n);
      }
    }
    if (t.kind == Tok::kLParen) {
      const Level level(*this, t);
      Next();
      const int inner = Implies();
      if (Peek().kind != Tok::kRParen) Fail(Peek(), "expected ')' to close the '(' at column " +
                                                       std::to_string(t.column) + ", got " + Describe(Peek()));
      Next();
      return inner;
    }
    return Atom();
  }

  // An optional [a, b] after a temporal operator.
  void Bound(Node* n) {
    n->has_bound = false;
    n->a_s = 0.0;
    n->b_s = kInf;
    if (Peek().kind != Tok::kLBracket) return;
    const Token& open = Next();
    n->has_bound = true;
    n->a_s = BoundValue(false);
    if (Peek().kind != Tok::kComma) Fail(Peek(), "expected ',' between the bounds of [a, b], got " + Describe(Peek()));
    Next();
    n->b_s = BoundValue(true);
    if (Peek().kind != Tok::kRBracket) Fail(Peek(), "expected ']' to close the bound, got " + Describe(Peek()));
    Next();
    if (n->a_s < 0.0) Fail(open, "expected a bound [a, b] with a >= 0 (seconds), got a = " + FormatNumber(n->a_s));
    if (n->b_s < n->a_s)
      Fail(open, "expected a bound [a, b] with b >= a, got [" + FormatNumber(n->a_s) + ", " + FormatNumber(n->b_s) + "]");
  }
  double BoundValue(bool allow_inf) {
    const Token& t = Peek();
    if (t.kind == Tok::kNumber) {
      Next();
      return t.number;
    }
    if (t.kind == Tok::kIdent && t.text == "inf" && allow_inf) {
      Next();
      return kInf;
    }
    if (t.kind == Tok::kIdent) {
      const auto it = constants_.find(t.text);
      if (it != constants_.end()) {
        Next();
        return it->second;
      }
    }
    Fail(t, std::string("expected a number of seconds") + (allow_inf ? ", 'inf'" : "") +
                " or a named constant in the bound, got " + Describe(t));
  }

  bool IsSignal(const Token& t, int* index) const {
    if (t.kind != Tok::kIdent) return false;
    for (std::size_t i = 0; i < signals_.size(); ++i)
      if (signals_[i].name == t.text) {
        *index = static_cast<int>(i);
        return true;
      }
    return false;
  }
  bool IsValue(const Token& t, double* v) const {
    if (t.kind == Tok::kNumber) {
      *v = t.number;
      return true;
    }
    if (t.kind == Tok::kIdent) {
      const auto it = constants_.find(t.text);
      if (it != constants_.end()) {
        *v = it->second;
        return true;
      }
    }
    return false;
  }
  std::string Available() const {
    std::string s = "available signals: ";
    for (std::size_t i = 0; i < signals_.size(); ++i) s += (i ? ", " : "") + signals_[i].name;
    if (!constants_.empty()) {
      s += "; named constants: ";
      bool first = true;
      for (const auto& [k, v] : constants_) {
        s += (first ? "" : ", ") + k;
        first = false;
      }
    }
    return s;
  }
  [[noreturn]] void FailOperand(const Token& t) const {
    if (t.kind == Tok::kIdent && !Keywords().count(t.text))
      Fail(t, "unknown signal '" + t.text + "'; " + Available());
    Fail(t, "expected a signal, a number, a named constant, '(' or an operator, got " + Describe(t));
  }

  int Atom() {
    const Token& first = Next();
    int signal = -1;
    double value = 0.0;
    const bool first_signal = IsSignal(first, &signal);
    if (!first_signal && !IsValue(first, &value)) FailOperand(first);
    const Token& cmp = Peek();
    if (cmp.kind != Tok::kCmp)
      Fail(cmp, "expected a comparison '<', '<=', '>' or '>=' after " + Describe(first) + ", got " + Describe(cmp));
    if (cmp.text == "==" || cmp.text == "!=" || cmp.text == "=" || cmp.text == "!")
      Fail(cmp, "expected '<', '<=', '>' or '>=' (no '" + cmp.text + "' on real-valued signals), got '" + cmp.text + "'");
    Next();
    const Token& second = Next();
    Node n;
    n.op = Op::kAtom;
    n.column = first.column;
    const bool less = cmp.text[0] == '<';
    if (first_signal) {
      int other = -1;
      if (IsSignal(second, &other))
        Fail(second, "expected a number or a named constant on one side of the comparison, got signal '" +
                         second.text + "' (compare a signal with a constant)");
      if (!IsValue(second, &n.constant)) {
        if (second.kind == Tok::kIdent && !Keywords().count(second.text))
          Fail(second, "unknown named constant '" + second.text + "'; " + Available());
        Fail(second, "expected a number or a named constant after '" + cmp.text + "', got " + Describe(second));
      }
      n.signal = signal;
      n.greater = !less;  // x > c: x − c; x < c: c − x
    } else {
      if (!IsSignal(second, &n.signal)) {
        if (second.kind == Tok::kIdent && !Keywords().count(second.text))
          Fail(second, "unknown signal '" + second.text + "'; " + Available());
        Fail(second, "expected a signal after '" + cmp.text + "' (compare a signal with a constant), got " +
                         Describe(second));
      }
      n.constant = value;
      n.greater = less;  // c < x: x − c
    }
    if (std::find(f_.signals_used.begin(), f_.signals_used.end(), n.signal) == f_.signals_used.end())
      f_.signals_used.push_back(n.signal);
    return Add(n);
  }

  std::vector<Token> toks_;
  std::size_t pos_{0};
  int level_{0};            // the parser's current recursion depth
  std::vector<int> depth_;  // each node's depth in the tree
  const std::vector<Signal>& signals_;
  const std::map<std::string, double>& constants_;
  Formula f_;
};

const char* OpName(Op op) {
  switch (op) {
    case Op::kAlways: return "always";
    case Op::kEventually: return "eventually";
    case Op::kHistorically: return "historically";
    case Op::kOnce: return "once";
    case Op::kUntil: return "until";
    case Op::kSince: return "since";
    default: return "operator";
  }
}

bool IsTemporal(Op op) {
  return op == Op::kAlways || op == Op::kEventually || op == Op::kHistorically || op == Op::kOnce ||
         op == Op::kUntil || op == Op::kSince;
}

// ---------------------------------------------------------------------------------------------
// Offline: block prefix/suffix aggregates (any associative operator, windows of at most L).

template <class T, class Combine>
class BlockAggregates {
 public:
  BlockAggregates(const std::vector<T>& x, std::size_t L, Combine c) : n_(x.size()), L_(L ? L : 1), c_(c) {
    pre_.resize(n_);
    suf_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) pre_[i] = (i % L_ == 0) ? x[i] : c_(pre_[i - 1], x[i]);
    for (std::size_t i = n_; i-- > 0;) {
      const bool block_end = (i + 1) % L_ == 0 || i + 1 == n_;
      suf_[i] = block_end ? x[i] : c_(x[i], suf_[i + 1]);
    }
  }
  /// Aggregate over [s, e] (e − s + 1 <= L, and a range inside one block starts at the block's
  /// start or ends at its end, which holds for windows cut at the trace's ends).
  T Query(std::size_t s, std::size_t e) const {
    if (s / L_ == e / L_) return s % L_ == 0 ? pre_[e] : suf_[s];
    return c_(suf_[s], pre_[e]);
  }

 private:
  std::size_t n_, L_;
  Combine c_;
  std::vector<T> pre_, suf_;
};

}  // namespace

int Formula::VerdictBody() const {
  if (root < 0) return -1;
  const Node& r = node(root);
  if (r.op == Op::kAlways && r.a_s == 0.0 && std::isinf(r.b_s)) return r.lhs;
  return -1;
}

std::int64_t Formula::Horizon(int i) const {
  const Node& n = node(i);
  auto sum = [](std::int64_t x, std::int64_t y) { return x < 0 || y < 0 ? -1 : x + y; };
  auto mx = [](std::int64_t x, std::int64_t y) { return x < 0 || y < 0 ? -1 : std::max(x, y); };
  switch (n.op) {
    case Op::kAtom: return 0;
    case Op::kNot: return Horizon(n.lhs);
    case Op::kAnd: case Op::kOr: case Op::kImplies: return mx(Horizon(n.lhs), Horizon(n.rhs));
    case Op::kAlways: case Op::kEventually: return sum(Horizon(n.lhs), n.b);
    case Op::kHistorically: case Op::kOnce: return Horizon(n.lhs);
    case Op::kUntil: return sum(mx(Horizon(n.lhs), Horizon(n.rhs)), n.b);
    case Op::kSince: return mx(Horizon(n.lhs), Horizon(n.rhs));
  }
  return -1;
}

Formula Parse(const std::string& text, const std::vector<Signal>& signals,
              const std::map<std::string, double>& constants) {
  for (const auto& [k, v] : constants) {
    (void)v;
    if (Keywords().count(k)) throw InputError("named constant '" + k + "': expected a name that is not an operator");
  }
  if (text.size() > kMaxFormulaChars)
    throw SyntaxError(1, "the formula is " + std::to_string(text.size()) + " characters long (at most " +
                             std::to_string(kMaxFormulaChars) + ")");
  Parser p(text, signals, constants);
  return p.Run();
}

void Discretise(Formula& f, double period_s) {
  GP_CHECK(period_s > 0.0, "Discretise needs a positive period");
  f.period_s = period_s;
  for (Node& n : f.nodes) {
    if (!IsTemporal(n.op)) continue;
    // The operator and its bound as written, for the messages (formatted only when one is thrown).
    auto where = [&n] {
      return std::string(OpName(n.op)) + "[" + FormatNumber(n.a_s) + ", " +
             (std::isinf(n.b_s) ? std::string("inf") : FormatNumber(n.b_s)) + "]";
    };
    const double a = n.a_s / period_s, b = n.b_s / period_s;
    n.a = static_cast<std::int64_t>(std::ceil(a - 1e-9));
    if (std::isinf(n.b_s)) {
      n.b = -1;
      continue;
    }
    if (b > 1e9) throw SyntaxError(n.column, "expected a bound of at most 1e9 control periods in " + where());
    n.b = static_cast<std::int64_t>(std::floor(b + 1e-9));
    const double width = n.b_s - n.a_s;
    if (width > 0.0 && width < period_s * (1.0 - 1e-9))
      throw SyntaxError(n.column, "the bound of " + where() + " is finer than the control period " +
                                      FormatNumber(period_s) + " s: expected b − a = 0 or >= the period");
    if (n.b < n.a)
      throw SyntaxError(n.column, "the bound of " + where() + " holds no control tick (period " +
                                      FormatNumber(period_s) + " s): expected a window containing a multiple of the period");
  }
}

std::string UnitOf(const Formula& f, const std::vector<Signal>& signals) {
  std::string unit;
  for (int s : f.signals_used) {
    const std::string& u = signals[static_cast<std::size_t>(s)].unit;
    if (u == "flag") continue;  // a flag's atoms say when, not how much
    if (unit.empty()) unit = u;
    else if (unit != u) return "mixed";
  }
  return unit.empty() ? "1" : unit;
}

std::vector<std::vector<double>> EvaluateOffline(const Formula& f, const std::vector<const double*>& columns,
                                                 std::size_t n) {
  GP_CHECK(f.period_s > 0.0, "EvaluateOffline needs a discretised formula");
  std::vector<std::vector<double>> r(f.nodes.size(), std::vector<double>(n));
  auto min_c = [](double x, double y) { return Min(x, y); };
  auto max_c = [](double x, double y) { return Max(x, y); };
  const auto N = static_cast<std::int64_t>(n);
  for (std::size_t k = 0; k < f.nodes.size(); ++k) {
    const Node& nd = f.nodes[k];
    std::vector<double>& out = r[k];
    switch (nd.op) {
      case Op::kAtom: {
        const double* x = columns[static_cast<std::size_t>(nd.signal)];
        for (std::size_t i = 0; i < n; ++i) out[i] = nd.greater ? x[i] - nd.constant : nd.constant - x[i];
        break;
      }
      case Op::kNot:
        for (std::size_t i = 0; i < n; ++i) out[i] = -r[static_cast<std::size_t>(nd.lhs)][i];
        break;
      case Op::kAnd: case Op::kOr: case Op::kImplies: {
        const auto& p = r[static_cast<std::size_t>(nd.lhs)];
        const auto& q = r[static_cast<std::size_t>(nd.rhs)];
        for (std::size_t i = 0; i < n; ++i)
          out[i] = nd.op == Op::kAnd ? Min(p[i], q[i]) : nd.op == Op::kOr ? Max(p[i], q[i]) : Max(-p[i], q[i]);
        break;
      }
      case Op::kAlways: case Op::kEventually: case Op::kHistorically: case Op::kOnce: {
        const bool is_min = nd.op == Op::kAlways || nd.op == Op::kHistorically;
        const bool future = nd.op == Op::kAlways || nd.op == Op::kEventually;
        const double identity = is_min ? kInf : -kInf;
        const auto& x = r[static_cast<std::size_t>(nd.lhs)];
        if (nd.b < 0) {
          // Unbounded: a running aggregate from the far end of the window.
          if (future) {
            double acc = identity;
            std::vector<double> tail(n + 1, identity);  // tail[j] = aggregate over [j, n)
            for (std::int64_t j = N - 1; j >= 0; --j) {
              acc = j == N - 1 ? x[static_cast<std::size_t>(j)] : (is_min ? Min(acc, x[static_cast<std::size_t>(j)]) : Max(acc, x[static_cast<std::size_t>(j)]));
              tail[static_cast<std::size_t>(j)] = acc;
            }
            for (std::int64_t i = 0; i < N; ++i) out[static_cast<std::size_t>(i)] = i + nd.a < N ? tail[static_cast<std::size_t>(i + nd.a)] : identity;
          } else {
            std::vector<double> head(n, identity);  // head[j] = aggregate over [0, j]
            for (std::int64_t j = 0; j < N; ++j)
              head[static_cast<std::size_t>(j)] = j == 0 ? x[0] : (is_min ? Min(head[static_cast<std::size_t>(j - 1)], x[static_cast<std::size_t>(j)]) : Max(head[static_cast<std::size_t>(j - 1)], x[static_cast<std::size_t>(j)]));
            for (std::int64_t i = 0; i < N; ++i) out[static_cast<std::size_t>(i)] = i - nd.a >= 0 ? head[static_cast<std::size_t>(i - nd.a)] : identity;
          }
          break;
        }
        const auto L = static_cast<std::size_t>(nd.b - nd.a + 1);
        auto agg = [&](auto c) {
          BlockAggregates<double, decltype(c)> blocks(x, L, c);
          for (std::int64_t i = 0; i < N; ++i) {
            std::int64_t s, e;
            if (future) { s = i + nd.a; e = std::min(i + nd.b, N - 1); }
            else { s = std::max<std::int64_t>(0, i - nd.b); e = i - nd.a; }
            out[static_cast<std::size_t>(i)] = (s > e || s >= N || e < 0) ? identity
                : blocks.Query(static_cast<std::size_t>(s), static_cast<std::size_t>(e));
          }
        };
        if (n > 0) {
          if (is_min) agg(min_c); else agg(max_c);
        }
        break;
      }
      case Op::kUntil: case Op::kSince: {
        const auto& phi = r[static_cast<std::size_t>(nd.lhs)];
        const auto& psi = r[static_cast<std::size_t>(nd.rhs)];
        if (n == 0) break;
        const bool until = nd.op == Op::kUntil;
        // Φ over the a samples next to t: [t, t+a) for until, (t−a, t] for since.
        std::vector<double> near(n, kInf);
        if (nd.a > 0) {
          BlockAggregates<double, decltype(min_c)> blocks(phi, static_cast<std::size_t>(nd.a), min_c);
          for (std::int64_t i = 0; i < N; ++i) {
            const std::int64_t s = until ? i : std::max<std::int64_t>(0, i - nd.a + 1);
            const std::int64_t e = until ? std::min(i + nd.a - 1, N - 1) : i;
            near[static_cast<std::size_t>(i)] = blocks.Query(static_cast<std::size_t>(s), static_cast<std::size_t>(e));
          }
        }
        // The aggregate of (φ, ψ) pairs over the far part of the window, [t+a, t+b] or [t−b, t−a].
        std::vector<double> far(n, -kInf);
        if (nd.b < 0) {
          if (until) {
            double u = -kInf;
            for (std::int64_t j = N - 1; j >= 0; --j) {
              const auto js = static_cast<std::size_t>(j);
              u = j == N - 1 ? psi[js] : Max(psi[js], Min(phi[js], u));
              far[js] = u;
            }
          } else {
            double v = -kInf;
            for (std::int64_t j = 0; j < N; ++j) {
              const auto js = static_cast<std::size_t>(j);
              v = j == 0 ? psi[js] : Max(psi[js], Min(phi[js], v));
              far[js] = v;
            }
          }
        } else {
          const auto L = static_cast<std::size_t>(nd.b - nd.a + 1);
          if (until) {
            std::vector<UntilSeg> segs(n);
            for (std::size_t j = 0; j < n; ++j) segs[j] = {phi[j], psi[j]};
            auto c = [](const UntilSeg& p, const UntilSeg& q) { return UntilSeg::Combine(p, q); };
            BlockAggregates<UntilSeg, decltype(c)> blocks(segs, L, c);
            for (std::int64_t s = 0; s < N; ++s)
              far[static_cast<std::size_t>(s)] = blocks.Query(static_cast<std::size_t>(s),
                                                              static_cast<std::size_t>(std::min(s + nd.b - nd.a, N - 1))).u;
          } else {
            std::vector<SinceSeg> segs(n);
            for (std::size_t j = 0; j < n; ++j) segs[j] = {phi[j], psi[j]};
            auto c = [](const SinceSeg& p, const SinceSeg& q) { return SinceSeg::Combine(p, q); };
            BlockAggregates<SinceSeg, decltype(c)> blocks(segs, L, c);
            for (std::int64_t s = 0; s < N; ++s)
              far[static_cast<std::size_t>(s)] = blocks.Query(static_cast<std::size_t>(std::max<std::int64_t>(0, s - (nd.b - nd.a))),
                                                              static_cast<std::size_t>(s)).u;
          }
        }
        for (std::int64_t i = 0; i < N; ++i) {
          const std::int64_t s = until ? i + nd.a : i - nd.a;
          const auto is = static_cast<std::size_t>(i);
          if (s < 0 || s >= N) { out[is] = -kInf; continue; }
          const double f_part = far[static_cast<std::size_t>(s)];
          out[is] = nd.a > 0 ? Min(near[is], f_part) : f_part;
        }
        break;
      }
    }
  }
  return r;
}

}  // namespace gaitproof::stl
