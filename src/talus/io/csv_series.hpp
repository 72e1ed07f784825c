#pragma once
// Time series as CSV: one header line, then one row per call, each appended with a single
// write so a reader (a live plot, a crash) never sees half a row.
#include <string>
#include <vector>

namespace talus::io {

class CsvSeries {
 public:
  // `columns` is the header; the first must be "time_s" and the others carry their unit in the
  // name ("front_x_m"). Names must be unique and free of ',', '"' and line breaks
  // (std::logic_error otherwise). Without `append`, the file is (re)created with the header.
  // With `append` (restart), an existing non-empty file must have exactly this header, or the
  // first of these columns only (a series of an older version: it is rewritten with this header
  // and nan in the columns its rows lack); IoError otherwise. A trailing partial row is dropped;
  // a missing or empty file gets the header. I/O failures throw IoError.
  CsvSeries(std::string path, std::vector<std::string> columns, bool append = false);

  // Appends one row; values.size() must equal the number of columns (std::logic_error).
  // Values are written as the shortest text that reads back to the same double.
  void row(const std::vector<double>& values);

  // Drops rows with time_s > `time` (restart from a checkpoint at `time`); rewrites atomically.
  void truncate_after(double time);

  const std::string& path() const { return path_; }
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  std::string header() const;

  std::string path_;
  std::vector<std::string> columns_;
};

}  // namespace talus::io
