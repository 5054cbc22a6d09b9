#include "store/trace.h"

#include <cstdio>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/quote.h"

namespace gaitproof {

std::size_t Trace::Column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  throw InputError("trace has no column '" + name + "'");
}

std::vector<double> Trace::Values(const std::string& name) const {
  const std::size_t c = Column(name);
  std::vector<double> out;
  out.reserve(rows.size());
  for (const auto& r : rows) out.push_back(r[c]);
  return out;
}

void Trace::WriteCsv(const std::string& path) const {
  // Written beside `path` and renamed over it; on any failure the partial file is removed.
  const std::string tmp = path + ".partial";
  auto fail = [&](int err) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw RuntimeFailure(path + ": cannot write trace file" + (err ? std::string(": ") + std::strerror(err) : ""));
  };
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) fail(errno);
  for (std::size_t i = 0; i < columns.size(); ++i)
    std::fprintf(f, "%s%s", i ? "," : "", columns[i].c_str());
  std::fputc('\n', f);
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) std::fprintf(f, "%s%.17g", i ? "," : "", r[i]);
    std::fputc('\n', f);
  }
  const bool write_error = std::ferror(f) != 0;
  const int write_errno = errno;
  if (std::fclose(f) != 0 || write_error) fail(write_error ? write_errno : errno);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(tmp, ec);
    throw RuntimeFailure(path + ": cannot write trace file: " + why);
  }
}

namespace {

/// Reads one line of at most kMaxTraceLineBytes into *line (without its '\n', and without the
/// '\r' of a CRLF file); false at the end of the file. A longer line is refused before it is
/// held whole.
bool ReadBoundedLine(std::istream& in, const std::string& path, long lineno, std::string* line) {
  line->clear();
  std::streambuf* buf = in.rdbuf();
  for (;;) {
    const int ch = buf->sbumpc();
    if (ch == std::char_traits<char>::eof()) {
      if (line->empty()) return false;
      break;
    }
    if (ch == '\n') break;
    if (line->size() == kMaxTraceLineBytes)
      throw InputError(path + ":" + std::to_string(lineno) + ": a line longer than " +
                       std::to_string(kMaxTraceLineBytes) + " bytes (expected CSV rows of numbers)");
    line->push_back(static_cast<char>(ch));
  }
  if (!line->empty() && line->back() == '\r') line->pop_back();  // CRLF
  return true;
}

std::vector<std::string> SplitCells(const std::string& line, const std::string& path, long lineno) {
  std::vector<std::string> cells;
  std::size_t from = 0;
  for (;;) {
    const std::size_t comma = line.find(',', from);
    const std::size_t to = comma == std::string::npos ? line.size() : comma;
    if (to - from > kMaxTraceFieldBytes)
      throw InputError(path + ":" + std::to_string(lineno) + ": field " + std::to_string(cells.size() + 1) + " is " +
                       std::to_string(to - from) + " bytes (at most " + std::to_string(kMaxTraceFieldBytes) +
                       "): " + QuoteInput(line.substr(from, kMaxQuotedChars + 1)));
    cells.push_back(line.substr(from, to - from));
    if (cells.size() > kMaxTraceColumns)
      throw InputError(path + ":" + std::to_string(lineno) + ": more than " + std::to_string(kMaxTraceColumns) +
                       " columns");
    if (comma == std::string::npos) return cells;
    from = comma + 1;
  }
}

}  // namespace

Trace Trace::ReadCsv(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
    throw InputError(path + ": not a regular file (expected a trace CSV)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open trace file");
  Trace t;
  std::string line;
  if (!ReadBoundedLine(in, path, 1, &line)) throw InputError(path + ": empty trace file");
  t.columns = SplitCells(line, path, 1);
  for (std::size_t i = 0; i < t.columns.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (t.columns[i] == t.columns[j])
        throw InputError(path + ":1: column " + QuoteInput(t.columns[i]) + " appears twice (columns " +
                         std::to_string(j + 1) + " and " + std::to_string(i + 1) + ")");
  long lineno = 1;
  while (ReadBoundedLine(in, path, lineno + 1, &line)) {
    ++lineno;
    if (line.empty()) continue;
    if (t.rows.size() == kMaxTraceRows)
      throw InputError(path + ": more than " + std::to_string(kMaxTraceRows) + " rows");
    std::vector<double> row;
    for (const std::string& cell : SplitCells(line, path, lineno)) {
      try {
        std::size_t used = 0;
        row.push_back(std::stod(cell, &used));
        if (used != cell.size()) throw std::invalid_argument(cell);
      } catch (const std::exception&) {
        throw InputError(path + ":" + std::to_string(lineno) + ": expected a number, got " + QuoteInput(cell));
      }
    }
    if (row.size() != t.columns.size())
      throw InputError(path + ":" + std::to_string(lineno) + ": expected " +
                       std::to_string(t.columns.size()) + " values");
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace gaitproof
