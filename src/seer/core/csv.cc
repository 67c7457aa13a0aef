#include "seer/core/csv.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "seer/core/error.h"
#include "seer/core/fs.h"
#include "seer/core/strings.h"

namespace seer {

std::string CsvNumber(double v) {
  if (std::isfinite(v) && std::floor(v) == v && std::fabs(v) < 1e15) {
    return std::to_string(static_cast<int64_t>(v));
  }
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

int CsvTable::Column(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

CsvTable ReadCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot open '" + path + "'");
  CsvTable t;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (t.columns.empty()) {
      t.columns = cells;
      continue;
    }
    if (cells.size() != t.columns.size()) {
      throw Error(path + ":" + std::to_string(line_no) + ": expected " +
                  std::to_string(t.columns.size()) + " values, got " +
                  std::to_string(cells.size()));
    }
    std::vector<double> row;
    for (const auto& c : cells) {
      double v = 0;
      auto r = std::from_chars(c.data(), c.data() + c.size(), v);
      if (r.ec != std::errc() || r.ptr != c.data() + c.size()) {
        if (c == "nan") {
          v = NAN;
        } else {
          throw Error(path + ":" + std::to_string(line_no) + ": '" + c + "' is not a number");
        }
      }
      row.push_back(v);
    }
    t.rows.push_back(std::move(row));
  }
  if (t.columns.empty()) throw Error("'" + path + "' has no header");
  return t;
}

CsvWriter::~CsvWriter() {
  if (file_) std::fclose(file_);
}

void CsvWriter::Open(const std::string& path, std::vector<std::string> columns,
                     std::optional<int64_t> keep_through_step) {
  path_ = path;
  columns_ = std::move(columns);
  const std::string header = Join(columns_, ",") + "\n";
  if (keep_through_step) {
    // Keep the rows up to the checkpoint, rewrite atomically, then append.
    const CsvTable t = ReadCsv(path);
    if (t.columns != columns_) throw Error("'" + path + "' has a different header than expected");
    const int step_col = t.Column("step");
    SEER_CHECK(step_col >= 0) << path << " has no step column";
    std::string text = header;
    for (const auto& row : t.rows) {
      if (row[step_col] > static_cast<double>(*keep_through_step)) continue;
      for (size_t i = 0; i < row.size(); ++i) text += (i ? "," : "") + CsvNumber(row[i]);
      text += "\n";
    }
    WriteFileAtomic(path, text);
    file_ = std::fopen(path.c_str(), "a");
  } else {
    file_ = std::fopen(path.c_str(), "w");
    if (file_) std::fputs(header.c_str(), file_);
  }
  if (!file_) throw Error("cannot open '" + path + "' for writing");
  std::fflush(file_);
}

void CsvWriter::Write(const std::vector<double>& values) {
  SEER_CHECK(values.size() == columns_.size())
      << path_ << ": row has " << values.size() << " values for " << columns_.size() << " columns";
  std::string line;
  for (size_t i = 0; i < values.size(); ++i) line += (i ? "," : "") + CsvNumber(values[i]);
  line += "\n";
  std::fputs(line.c_str(), file_);
  std::fflush(file_);
}

}  // namespace seer
