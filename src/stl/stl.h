#pragma once
/// Requirements as discrete-time signal temporal logic (docs/requirements.md): the formula
/// language, its parser and its quantitative robustness over a sampled trace.
///
///   formula := formula 'implies' formula | formula 'or' formula | formula 'and' formula
///            | formula ('until' | 'since') [bound] formula
///            | 'not' formula | ('always' | 'eventually' | 'historically' | 'once') [bound] formula
///            | '(' formula ')' | atom
///   atom    := signal cmp value | value cmp signal          cmp := '<' | '<=' | '>' | '>='
///   value   := number | named constant                      bound := '[' a ',' (b | 'inf') ']'
///
/// Precedence from loosest: implies (right-associative), or, and, until/since (left), the
/// unary operators. Bounds are in seconds; a window [a, b] holds the samples whose offset from
/// the evaluation time lies in [a, b] (future operators) or in [−b, −a] (past operators).
///
/// Robustness ρ(φ, t) is in the unit of the atoms' signals, positive = satisfied, with the
/// discrete-time semantics of docs/requirements.md §2: x < c and x <= c give c − x, x > c and
/// x >= c give x − c; not = −ρ; and = min; or = max; a implies b = max(−ρa, ρb); always and
/// historically = min over the window (+inf when it is empty), eventually and once = max (−inf);
/// (φ until[a,b] ψ)(t) = max over t' in t + [a, b] of min(ψ(t'), min of φ over [t, t'));
/// (φ since[a,b] ψ)(t) = max over t' in t − [a, b] of min(ψ(t'), min of φ over (t', t]).
/// Windows are cut at the ends of the trace. An undefined sample (NaN) is absorbing: every
/// robustness value that depends on it is undefined.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/error.h"

namespace gaitproof::stl {

enum class Op { kAtom, kNot, kAnd, kOr, kImplies, kAlways, kEventually, kHistorically, kOnce, kUntil, kSince };

/// One node of a formula. Children come before their parents in Formula::nodes.
struct Node {
  Op op{Op::kAtom};
  int lhs{-1};           ///< the operand of a unary operator; φ of until/since
  int rhs{-1};           ///< ψ of until/since; the right operand of and/or/implies
  int column{1};         ///< 1-based column of the operator (or the atom) in the formula text
  // Atoms: ρ = x − constant (greater) or constant − x (!greater).
  int signal{-1};        ///< index into the signal list the formula was parsed against
  bool greater{true};
  double constant{0.0};
  // Temporal operators.
  bool has_bound{false};
  double a_s{0.0};
  double b_s{0.0};       ///< +inf when unbounded
  std::int64_t a{0};     ///< window in samples (after Discretise)
  std::int64_t b{-1};    ///< −1 when unbounded
};

/// A parsed formula over a list of signals.
struct Formula {
  std::string text;
  std::vector<Node> nodes;
  int root{-1};
  std::vector<int> signals_used;  ///< distinct signal indices, in order of first use
  double period_s{0.0};           ///< control period the bounds were discretised with (0: not yet)

  const Node& node(int i) const { return nodes[static_cast<std::size_t>(i)]; }
  /// The body of an outermost unbounded `always` (no bound or [0, inf)): the requirement's
  /// margin signal (docs/requirements.md §4); −1 when the formula has no such outer operator.
  int VerdictBody() const;
  /// Samples of future a value at a node needs; −1 when unbounded (Discretise first).
  std::int64_t Horizon(int node) const;
};

/// A signal the formula may name, with its unit ("m", "1", "rad", "s", "flag" for 0/1, ...).
struct Signal {
  std::string name;
  std::string unit;
};

/// A parse or bound error: the 1-based column in the formula and what was expected.
class SyntaxError : public InputError {
 public:
  SyntaxError(int column, const std::string& what)
      : InputError("column " + std::to_string(column) + ": " + what), column_(column), what_(what) {}
  int column() const { return column_; }
  const std::string& expected() const { return what_; }

 private:
  int column_;
  std::string what_;
};

/// Limits of a formula (docs/requirements.md §3): its text, and how deep its operators nest (the
/// parser, the offline and online evaluators walk the tree by recursion).
constexpr std::size_t kMaxFormulaChars = 65536;
constexpr int kMaxFormulaDepth = 200;

/// Parses `text` against `signals` and the named `constants`. Throws SyntaxError (unknown
/// signal: the message lists the available ones; `==` refused; a bound with b < a or a < 0;
/// a text over kMaxFormulaChars; operators or parentheses nested over kMaxFormulaDepth deep).
Formula Parse(const std::string& text, const std::vector<Signal>& signals,
              const std::map<std::string, double>& constants = {});

/// Converts every bound to samples of `period_s`: a window holds the sample offsets k with
/// k·period_s in [a, b] (to 1e-9 of a period). Throws SyntaxError for a window shorter than one
/// period that is not a single instant ("finer than the control period") or one holding no
/// sample.
void Discretise(Formula& f, double period_s);

/// The unit of the formula's robustness: the common unit of the signals its atoms compare,
/// leaving out signals of unit "flag" (0/1 conditions that say when, not how much), or "mixed";
/// "1" when only flags are compared.
std::string UnitOf(const Formula& f, const std::vector<Signal>& signals);

/// Offline robustness of every node at every sample: result[node][k]. `columns[s]` holds the n
/// samples of signal s (only the signals the formula uses are read). O(n) per node (block
/// prefix/suffix aggregates for windows). Precondition: Discretise was called.
std::vector<std::vector<double>> EvaluateOffline(const Formula& f, const std::vector<const double*>& columns,
                                                 std::size_t n);

}  // namespace gaitproof::stl
