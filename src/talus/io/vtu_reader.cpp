#include "talus/io/vtu_reader.hpp"

#include <cstring>

#include "talus/core/error.hpp"
#include "talus/io/atomic_file.hpp"

namespace talus::io {

namespace {

std::string attr(const std::string& element, const std::string& name) {
  const auto k = element.find(" " + name + "=\"");
  if (k == std::string::npos) return "";
  const auto b = k + name.size() + 3;
  return element.substr(b, element.find('"', b) - b);
}

// Bytes of the appended block of the DataArray called `name`, with its type checked.
std::string block(const std::string& file, size_t data_start, const std::string& name,
                  const std::string& type, const std::string& path) {
  size_t pos = 0;
  while ((pos = file.find("<DataArray", pos)) != std::string::npos && pos < data_start) {
    const auto end = file.find('>', pos);
    const std::string e = file.substr(pos, end - pos);
    pos = end;
    if (attr(e, "Name") != name) continue;
    if (attr(e, "type") != type || attr(e, "format") != "appended")
      throw IoError(path + ": array '" + name + "' is not " + type + " in appended format");
    const size_t off = data_start + std::stoull(attr(e, "offset"));
    std::uint64_t n = 0;
    if (off + 8 > file.size()) throw IoError(path + ": truncated appended data");
    std::memcpy(&n, file.data() + off, 8);
    if (off + 8 + n > file.size()) throw IoError(path + ": truncated array '" + name + "'");
    return file.substr(off + 8, n);
  }
  throw IoError(path + ": no array '" + name + "'");
}

template <class T>
std::vector<T> as(const std::string& bytes) {
  std::vector<T> v(bytes.size() / sizeof(T));
  std::memcpy(v.data(), bytes.data(), v.size() * sizeof(T));
  return v;
}

std::vector<std::array<double, 3>> triples(const std::string& bytes) {
  const auto d = as<double>(bytes);
  std::vector<std::array<double, 3>> v(d.size() / 3);
  for (size_t i = 0; i < v.size(); ++i) v[i] = {d[3 * i], d[3 * i + 1], d[3 * i + 2]};
  return v;
}

}  // namespace

VtuFrame read_vtu(const std::string& path) {
  const std::string file = read_file(path);
  const std::string marker = "<AppendedData encoding=\"raw\">";
  const auto m = file.find(marker);
  if (m == std::string::npos) throw IoError(path + ": not a Talus VTU file (no raw appended data)");
  const auto us = file.find('_', m + marker.size());
  if (us == std::string::npos) throw IoError(path + ": malformed appended data");
  const size_t data = us + 1;
  VtuFrame f;
  f.points = triples(block(file, data, "Points", "Float64", path));
  f.velocity = triples(block(file, data, "velocity", "Float64", path));
  f.kind = as<std::uint8_t>(block(file, data, "kind", "UInt8", path));
  const auto t = as<double>(block(file, data, "TimeValue", "Float64", path));
  if (!t.empty()) f.time = t[0];
  if (f.kind.size() != f.points.size() || f.velocity.size() != f.points.size())
    throw IoError(path + ": arrays of different lengths");
  return f;
}

}  // namespace talus::io
