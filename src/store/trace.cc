#include "store/trace.h"

#include <cstdio>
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
  const std::string tmp = path + ".partial";
  {
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    if (!f) throw RuntimeFailure(path + ": cannot write trace file");
    for (std::size_t i = 0; i < columns.size(); ++i)
      std::fprintf(f, "%s%s", i ? "," : "", columns[i].c_str());
    std::fputc('\n', f);
    for (const auto& r : rows) {
      for (std::size_t i = 0; i < r.size(); ++i) std::fprintf(f, "%s%.17g", i ? "," : "", r[i]);
      std::fputc('\n', f);
    }
    if (std::fclose(f) != 0) throw RuntimeFailure(path + ": cannot write trace file");
  }
  std::filesystem::rename(tmp, path);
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
