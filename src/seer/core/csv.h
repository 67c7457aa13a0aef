// Metrics CSV writer (train.csv, eval.csv): a fixed header, one row per record, flushed per row.
//
// On resume, Open(..., keep_through_step) rewrites the file keeping only the rows whose `step`
// column is <= the checkpoint's step, so rows written after the checkpoint are not duplicated.
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace seer {

class CsvWriter {
 public:
  CsvWriter() = default;
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  ~CsvWriter();

  // Creates `path` with `columns` as header. With keep_through_step, the file must exist with the
  // same header; rows with step > keep_through_step are dropped. The first column must be "step"
  // or the step column is found by name.
  void Open(const std::string& path, std::vector<std::string> columns,
            std::optional<int64_t> keep_through_step = std::nullopt);
  // One row; values.size() must equal the number of columns.
  void Write(const std::vector<double>& values);
  const std::vector<std::string>& columns() const { return columns_; }
  const std::string& path() const { return path_; }

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  std::vector<std::string> columns_;
};

// Formats a double for CSV: integers without a decimal part, others with up to 17 significant
// digits (round-trip exact).
std::string CsvNumber(double v);

// Reads a CSV written by CsvWriter: header and rows of numbers. Throws seer::Error naming the file
// and line on malformed content.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int Column(const std::string& name) const;  // -1 if absent
};
CsvTable ReadCsv(const std::string& path);

}  // namespace seer
