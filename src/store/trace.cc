#include "store/trace.h"

#include <cstdio>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"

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

Trace Trace::ReadCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open trace file");
  Trace t;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ": empty trace file");
  {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) t.columns.push_back(cell);
  }
  long lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      try {
        std::size_t used = 0;
        row.push_back(std::stod(cell, &used));
        if (used != cell.size()) throw std::invalid_argument(cell);
      } catch (const std::exception&) {
        throw InputError(path + ":" + std::to_string(lineno) + ": expected a number, got '" + cell + "'");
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
