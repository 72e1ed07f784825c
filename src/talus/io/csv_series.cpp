#include "talus/io/csv_series.hpp"

#include <charconv>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "talus/core/error.hpp"
#include "talus/io/atomic_file.hpp"

namespace talus::io {

namespace {

void append_shortest(std::string& out, double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

// f(row) for each complete row of a series' text after its header line, in order (a partial
// last row, without its line break, is left out).
template <class F>
void for_each_row(const std::string& text, F&& f) {
  size_t pos = text.find('\n');
  pos = pos == std::string::npos ? text.size() : pos + 1;  // skip the header
  while (pos < text.size()) {
    const size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) break;
    f(std::string_view(text.data() + pos, eol - pos));
    pos = eol + 1;
  }
}

}  // namespace

CsvSeries::CsvSeries(std::string path, std::vector<std::string> columns, bool append)
    : path_(std::move(path)), columns_(std::move(columns)) {
  if (columns_.empty() || columns_.front() != "time_s")
    throw std::logic_error("CsvSeries '" + path_ + "': the first column must be time_s");
  std::set<std::string> seen;
  for (const auto& c : columns_) {
    if (c.empty() || c.find_first_of(",\"\n\r") != std::string::npos)
      throw std::logic_error("CsvSeries '" + path_ + "': bad column name \"" + c + "\"");
    if (!seen.insert(c).second)
      throw std::logic_error("CsvSeries '" + path_ + "': duplicate column \"" + c + "\"");
  }

  const std::string head = header();
  std::error_code ec;
  if (!append || !std::filesystem::exists(path_, ec)) {
    write_file_atomic(path_, head);
    return;
  }
  std::string text = read_file(path_);
  if (text.empty()) {
    write_file_atomic(path_, head);
    return;
  }
  const size_t eol = text.find('\n');
  const std::string_view existing(text.data(), eol == std::string::npos ? text.size() : eol);
  const std::string_view wanted = std::string_view(head).substr(0, head.size() - 1);
  if (existing != wanted) {
    // A series written with fewer columns (a run of an older version, restarted by this one):
    // when its columns are the first of these, its rows get nan in the columns it lacked.
    const bool prefix = eol != std::string::npos && wanted.size() > existing.size() &&
                        wanted.substr(0, existing.size()) == existing &&
                        wanted[existing.size()] == ',';
    if (!prefix)
      throw IoError("cannot append to '" + path_ + "': its header \"" + std::string(existing) +
                    "\" differs from \"" + std::string(wanted) + "\"");
    size_t missing = 0;
    for (const char ch : wanted.substr(existing.size())) missing += ch == ',';
    std::string pad;
    for (size_t k = 0; k < missing; ++k) pad += ",nan";
    std::string out = head;
    for_each_row(text, [&](std::string_view line) {  // (a partial last row is dropped)
      out.append(line);
      out += pad;
      out += '\n';
    });
    write_file_atomic(path_, out);
    return;
  }
  if (text.back() != '\n') {
    // A row cut short by a crash: drop it so the next row starts on its own line.
    text.resize(text.rfind('\n') + 1);
    write_file_atomic(path_, text);
  }
}

std::string CsvSeries::header() const {
  std::string h;
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (i) h += ',';
    h += columns_[i];
  }
  h += '\n';
  return h;
}

void CsvSeries::row(const std::vector<double>& values) {
  if (values.size() != columns_.size())
    throw std::logic_error("CsvSeries '" + path_ + "': row of " + std::to_string(values.size()) +
                           " values for " + std::to_string(columns_.size()) + " columns");
  std::string line;
  line.reserve(values.size() * 24);
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) line += ',';
    append_shortest(line, values[i]);
  }
  line += '\n';
  append_line(path_, line);
}

void CsvSeries::truncate_after(double time) {
  const std::string text = read_file(path_);
  std::string out = header();
  for_each_row(text, [&](std::string_view line) {
    double t = 0.0;
    const auto r = std::from_chars(line.data(), line.data() + line.size(), t);
    if (r.ec != std::errc())
      throw IoError("'" + path_ + "': row without a time: \"" + std::string(line) + "\"");
    if (t <= time) {
      out.append(line);
      out += '\n';
    }
  });
  write_file_atomic(path_, out);
}

}  // namespace talus::io
