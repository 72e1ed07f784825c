#include "talus/io/vtu_writer.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <set>
#include <stdexcept>
#include <string_view>
#include <type_traits>

#include "talus/io/atomic_file.hpp"

namespace talus::io {

namespace {

constexpr std::uint8_t kVtkVertex = 1;

template <class T>
constexpr const char* vtk_type() {
  if constexpr (std::is_same_v<T, double>) return "Float64";
  if constexpr (std::is_same_v<T, float>) return "Float32";
  if constexpr (std::is_same_v<T, std::int64_t>) return "Int64";
  if constexpr (std::is_same_v<T, std::int32_t>) return "Int32";
  if constexpr (std::is_same_v<T, std::int16_t>) return "Int16";
  if constexpr (std::is_same_v<T, std::uint8_t>) return "UInt8";
}

std::string xml_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Collects the appended blocks and the matching DataArray elements.
class Appended {
 public:
  template <class T>
  std::string array(const std::string& name, int components, const std::vector<T>& values,
                    const char* extra_attrs = "") {
    const std::uint64_t offset = data_.size();
    const std::uint64_t nbytes = values.size() * sizeof(T);
    char header[sizeof nbytes];
    std::memcpy(header, &nbytes, sizeof nbytes);
    data_.append(header, sizeof header);
    if (nbytes > 0) data_.append(reinterpret_cast<const char*>(values.data()), nbytes);
    std::string e = "<DataArray type=\"";
    e += vtk_type<T>();
    e += "\" Name=\"" + xml_escape(name) + "\"";
    if (components != 1) e += " NumberOfComponents=\"" + std::to_string(components) + "\"";
    e += extra_attrs;
    e += " format=\"appended\" offset=\"" + std::to_string(offset) + "\"/>";
    return e;
  }
  const std::string& data() const { return data_; }
  // The blocks, handed over (for the file to be composed in their storage, without a copy).
  std::string take() { return std::move(data_); }
  void reserve(size_t n) { data_.reserve(n); }

 private:
  std::string data_;
};

template <class T, class F>
std::vector<T> gather(const std::vector<Index>& rows, F f) {
  std::vector<T> out;
  out.reserve(rows.size());
  for (Index i : rows) out.push_back(static_cast<T>(f(static_cast<size_t>(i))));
  return out;
}

template <int D>
void check_sizes(const ParticleSet<D>& ps) {
  const size_t n = ps.x.size();
  if (ps.u.size() != n || ps.p.size() != n || ps.n.size() != n || ps.kind.size() != n ||
      ps.material.size() != n || ps.surface.size() != n || ps.id.size() != n)
    throw std::logic_error("write_vtu: ParticleSet field vectors differ in size");
}

}  // namespace

template <int D>
std::string vtu_bytes(const ParticleSet<D>& ps, double time, const std::vector<Index>* subset,
                      const ExtraScalars& extra_scalars) {
  static_assert(D == 2 || D == 3);
  check_sizes(ps);
  const Index total = ps.size();

  std::vector<Index> rows;
  if (subset) {
    rows = *subset;
    for (Index i : rows)
      if (i < 0 || i >= total)
        throw std::logic_error("write_vtu: subset index " + std::to_string(i) + " outside [0, " +
                               std::to_string(total) + ")");
  } else {
    rows.resize(static_cast<size_t>(total));
    for (Index i = 0; i < total; ++i) rows[static_cast<size_t>(i)] = i;
  }
  const size_t count = rows.size();

  std::set<std::string> names{"id",       "kind",           "material",    "velocity",
                              "pressure", "number_density", "free_surface"};
  for (const auto& [name, values] : extra_scalars) {
    if (name.empty()) throw std::logic_error("write_vtu: extra scalar with an empty name");
    if (!names.insert(name).second)
      throw std::logic_error("write_vtu: duplicate array name '" + name + "'");
    if (values == nullptr) throw std::logic_error("write_vtu: extra scalar '" + name + "' is null");
    if (values->size() != static_cast<size_t>(total))
      throw std::logic_error("write_vtu: extra scalar '" + name + "' has " +
                             std::to_string(values->size()) + " values for " +
                             std::to_string(total) + " particles");
  }

  Appended app;
  // The exact size of the blocks (each with its 8-byte length) and room for the XML around them,
  // so that the data is never reallocated nor copied: the largest allocation of a run can be
  // this string.
  const size_t per_point = 8 + 1 + 2 + 24 + 8 + 8 + 1 + 24 + 8 + 8 + 1 + 8 * extra_scalars.size();
  const size_t arrays = 12 + extra_scalars.size();
  constexpr size_t kXmlRoom = 16384;
  app.reserve(count * per_point + 8 * (arrays + 1) + kXmlRoom);

  const std::string time_array =
      app.array("TimeValue", 1, std::vector<double>{time}, " NumberOfTuples=\"1\"");

  std::vector<double> points(3 * count, 0.0);
  std::vector<double> velocity(3 * count, 0.0);
  for (size_t r = 0; r < count; ++r) {
    const size_t i = static_cast<size_t>(rows[r]);
    for (int d = 0; d < D; ++d) {
      points[3 * r + static_cast<size_t>(d)] = ps.x[i][d];
      velocity[3 * r + static_cast<size_t>(d)] = ps.u[i][d];
    }
  }

  std::vector<std::string> point_data;
  point_data.push_back(
      app.array("id", 1, gather<std::int64_t>(rows, [&](size_t i) { return ps.id[i]; })));
  point_data.push_back(app.array("kind", 1, gather<std::uint8_t>(rows, [&](size_t i) {
                                   return static_cast<std::uint8_t>(ps.kind[i]);
                                 })));
  point_data.push_back(app.array(
      "material", 1, gather<std::int16_t>(rows, [&](size_t i) { return ps.material[i]; })));
  point_data.push_back(app.array("velocity", 3, velocity));
  point_data.push_back(
      app.array("pressure", 1, gather<double>(rows, [&](size_t i) { return ps.p[i]; })));
  point_data.push_back(
      app.array("number_density", 1, gather<double>(rows, [&](size_t i) { return ps.n[i]; })));
  point_data.push_back(app.array(
      "free_surface", 1, gather<std::uint8_t>(rows, [&](size_t i) { return ps.surface[i]; })));
  for (const auto& extra : extra_scalars) {
    const std::vector<double>& field = *extra.second;
    point_data.push_back(
        app.array(extra.first, 1, gather<double>(rows, [&](size_t i) { return field[i]; })));
  }

  const std::string points_array = app.array("Points", 3, points);

  std::vector<std::int64_t> connectivity(count), offsets(count);
  for (size_t r = 0; r < count; ++r) {
    connectivity[r] = static_cast<std::int64_t>(r);
    offsets[r] = static_cast<std::int64_t>(r + 1);
  }
  const std::string conn_array = app.array("connectivity", 1, connectivity);
  const std::string offs_array = app.array("offsets", 1, offsets);
  const std::string type_array =
      app.array("types", 1, std::vector<std::uint8_t>(count, kVtkVertex));

  const char* order = std::endian::native == std::endian::big ? "BigEndian" : "LittleEndian";
  const std::string n = std::to_string(count);
  std::string out;
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"";
  out += order;
  out += "\" header_type=\"UInt64\">\n";
  out +=
      "  <!-- Talus particles. SI units; pressure is gauge (Pa, 0 at the free surface); "
      "kind: 0 fluid, 1 solid, 2 wall, 3 dummy. -->\n";
  out += "  <UnstructuredGrid>\n";
  out += "    <FieldData>\n      " + time_array + "\n    </FieldData>\n";
  out += "    <Piece NumberOfPoints=\"" + n + "\" NumberOfCells=\"" + n + "\">\n";
  out += "      <PointData Scalars=\"pressure\" Vectors=\"velocity\">\n";
  for (const auto& e : point_data) out += "        " + e + "\n";
  out += "      </PointData>\n";
  out += "      <Points>\n        " + points_array + "\n      </Points>\n";
  out += "      <Cells>\n";
  out += "        " + conn_array + "\n        " + offs_array + "\n        " + type_array + "\n";
  out += "      </Cells>\n";
  out += "    </Piece>\n";
  out += "  </UnstructuredGrid>\n";
  out += "  <AppendedData encoding=\"raw\">\n_";
  std::string file = app.take();
  file.insert(0, out);  // within the reserved room: moves the data once, allocates nothing
  file += "\n  </AppendedData>\n</VTKFile>\n";
  return file;
}

template <int D>
void write_vtu(const std::string& path, const ParticleSet<D>& ps, double time,
               const std::vector<Index>* subset, const ExtraScalars& extra_scalars) {
  write_file_atomic(path, vtu_bytes(ps, time, subset, extra_scalars));
}

template void write_vtu<2>(const std::string&, const ParticleSet<2>&, double,
                           const std::vector<Index>*, const ExtraScalars&);
template void write_vtu<3>(const std::string&, const ParticleSet<3>&, double,
                           const std::vector<Index>*, const ExtraScalars&);
template std::string vtu_bytes<2>(const ParticleSet<2>&, double, const std::vector<Index>*,
                                  const ExtraScalars&);
template std::string vtu_bytes<3>(const ParticleSet<3>&, double, const std::vector<Index>*,
                                  const ExtraScalars&);

}  // namespace talus::io
