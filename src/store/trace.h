#pragma once
/// A per-tick trace of one replayed episode: named numeric columns, one row per control tick.
/// Written as CSV by `gaitproof replay` and read by the report for the worst episode's figure.
///
/// Columns written by the episode loop (in this order):
///   t, lambda, t_step, T_nominal_remaining, est_cx, est_vx, est_cy, est_vy,
///   y_offset, dT, L_y, x_offset, L_x, true_cx, true_vx, true_cy, true_vy, zmp_x, zmp_y, cp_x, cp_y,
///   step_count, foot_x_W, foot_y_W, foot_yaw_W, com_x_W, com_y_W, zmp_x_W, zmp_y_W, cp_x_W, cp_y_W,
///   push_x_N, push_y_N, push_z_N, then margin_<requirement id> for each requirement of the
///   campaign (the monitor's margin after the tick; NaN where it has none), then the formula
///   signals after the tick (time_s, com_x_m, …, zmp_margin, cp_margin, …; docs/requirements.md §5)
/// est_/true_ states are in the current support frame {A} at the start of the tick; the five
/// outputs (y_offset, dT, L_y, x_offset, L_x) are what the controller computed that tick;
/// zmp/cp are in {A}; *_W columns are in the world frame; foot_* is the support ankle.
#include <string>
#include <vector>

namespace gaitproof {

/// Limits of a trace CSV read back (docs/fuzzing.md, "Limits of every parser").
constexpr std::size_t kMaxTraceLineBytes = 1u << 20;
constexpr std::size_t kMaxTraceFieldBytes = 256;
constexpr std::size_t kMaxTraceColumns = 4096;
constexpr std::size_t kMaxTraceRows = 10000000;

struct Trace {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  /// Index of a column; throws InputError if absent.
  std::size_t Column(const std::string& name) const;
  /// One column as a vector.
  std::vector<double> Values(const std::string& name) const;

  /// Writes CSV (header + rows, round-trip precision) to `path` atomically (temp file + rename).
  void WriteCsv(const std::string& path) const;
  /// Reads a CSV written by WriteCsv (LF or CRLF lines). Throws InputError naming the file on
  /// malformed input: a line over kMaxTraceLineBytes, a field over kMaxTraceFieldBytes, more
  /// than kMaxTraceColumns columns or kMaxTraceRows rows, a column name given twice, a cell
  /// that is not a number (quoted at most kMaxQuotedChars characters, core/quote.h).
  static Trace ReadCsv(const std::string& path);
};

}  // namespace gaitproof
