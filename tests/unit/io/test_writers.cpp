// Output writers: what is written must read back exactly, whole, and in the documented layout.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "talus/core/error.hpp"
#include "talus/io/atomic_file.hpp"
#include "talus/io/csv_series.hpp"
#include "talus/io/json.hpp"
#include "talus/io/pvd_writer.hpp"
#include "talus/io/vtu_writer.hpp"

namespace fs = std::filesystem;
using namespace talus;
using namespace talus::io;

namespace {

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("talus_io_" + std::string(info->test_suite_name()) + "_" +
                                        info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// Minimal reader of our own VTU layout: attributes of each DataArray and its appended block.
struct VtuArray {
  std::string type;
  int components = 1;
  std::string bytes;  // the raw values, without the UInt64 count
};

struct Vtu {
  std::string header;  // XML text before the appended data
  std::map<std::string, VtuArray> arrays;
  size_t appended_size = 0;  // bytes between '_' and the closing tag
  size_t blocks_size = 0;    // sum of the blocks (counts + data)
};

std::string attr(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const size_t p = tag.find(key);
  if (p == std::string::npos) return {};
  const size_t b = p + key.size();
  return tag.substr(b, tag.find('"', b) - b);
}

Vtu parse_vtu(const std::string& text) {
  Vtu v;
  const std::string marker = "<AppendedData encoding=\"raw\">";
  const size_t ad = text.find(marker);
  EXPECT_NE(ad, std::string::npos);
  if (ad == std::string::npos) return v;
  v.header = text.substr(0, ad);
  const size_t base = text.find('_', ad + marker.size()) + 1;
  const size_t close = text.rfind("</AppendedData>");
  v.appended_size = text.find_last_not_of(" \n", close - 1) + 1 - base;
  for (size_t p = 0; (p = v.header.find("<DataArray", p)) != std::string::npos; ++p) {
    const std::string tag = v.header.substr(p, v.header.find('>', p) - p);
    VtuArray a;
    a.type = attr(tag, "type");
    const std::string nc = attr(tag, "NumberOfComponents");
    a.components = nc.empty() ? 1 : std::stoi(nc);
    EXPECT_EQ(attr(tag, "format"), "appended") << tag;
    const size_t off = std::stoull(attr(tag, "offset"));
    std::uint64_t nbytes = 0;
    EXPECT_LE(base + off + 8, close);
    std::memcpy(&nbytes, text.data() + base + off, 8);
    EXPECT_LE(base + off + 8 + nbytes, close);
    a.bytes = text.substr(base + off + 8, nbytes);
    v.blocks_size += 8 + nbytes;
    v.arrays[attr(tag, "Name")] = a;
  }
  return v;
}

template <class T>
std::vector<T> values(const VtuArray& a) {
  EXPECT_EQ(a.bytes.size() % sizeof(T), 0u);
  std::vector<T> out(a.bytes.size() / sizeof(T));
  std::memcpy(out.data(), a.bytes.data(), a.bytes.size());
  return out;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Values with full mantissas, a negative zero and extremes, so any rounding shows.
template <int D>
ParticleSet<D> sample_particles(int count) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ParticleSet<D> ps;
  for (int i = 0; i < count; ++i) {
    Vec<D> x;
    for (int d = 0; d < D; ++d) x[d] = u(rng) * 0.3;
    ps.add(x, static_cast<Kind>(i % 4), i % 3, 1000 + 7 * i);
    for (int d = 0; d < D; ++d) ps.u.back()[d] = u(rng);
    ps.p.back() = 1.0e4 * u(rng);
    ps.n.back() = 6.0 + u(rng);
    ps.surface.back() = static_cast<std::uint8_t>(i % 2);
  }
  ps.p[0] = -0.0;
  ps.p[1] = std::numeric_limits<double>::denorm_min();
  ps.p[2] = 1.0 / 3.0;
  return ps;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
using AtomicFile = TempDir;

TEST_F(AtomicFile, WritesContentAndLeavesNoTemporary) {
  const std::string p = path("a.bin");
  std::string bytes("binary\0data\n", 12);
  write_file_atomic(p, bytes);
  EXPECT_EQ(slurp(p), bytes);
  write_file_atomic(p, "second");  // replaces
  EXPECT_EQ(slurp(p), "second");
  EXPECT_FALSE(fs::exists(p + ".tmp"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(AtomicFile, MissingFolderThrowsIoErrorNamingPathAndReason) {
  try {
    write_file_atomic("/nonexistent/dir/file", "x");
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/nonexistent/dir/file"), std::string::npos) << what;
    EXPECT_NE(what.find(std::strerror(ENOENT)), std::string::npos) << what;
  }
  EXPECT_THROW(append_line("/nonexistent/dir/file.csv", "1,2"), IoError);
  EXPECT_THROW(read_file("/nonexistent/dir/file"), IoError);
}

TEST_F(AtomicFile, FailedRenameRemovesTemporary) {
  const std::string target = path("is_a_folder");
  fs::create_directory(target);
  fs::create_directory(target + "/child");  // a non-empty folder cannot be replaced by a file
  EXPECT_THROW(write_file_atomic(target, "x"), IoError);
  EXPECT_FALSE(fs::exists(target + ".tmp"));
  EXPECT_TRUE(fs::is_directory(target));
}

// A full disk, played by the file size limit of the process (RLIMIT_FSIZE, what `ulimit -f`
// sets) with SIGXFSZ ignored, so that write(2) fails with EFBIG once a file would grow past it.
// Restores both when it goes out of scope.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    getrlimit(RLIMIT_FSIZE, &old_);
    rlimit r = old_;
    r.rlim_cur = bytes;
    ok_ = setrlimit(RLIMIT_FSIZE, &r) == 0;
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, old_handler_);
  }
  bool ok() const { return ok_; }

 private:
  rlimit old_{};
  void (*old_handler_)(int) = SIG_DFL;
  bool ok_ = false;
};

TEST_F(AtomicFile, FullDiskLeavesThePreviousFileAndNoTemporary) {
  const std::string p = path("frame.vtu");
  write_file_atomic(p, "the previous frame");
  {
    FileSizeLimit limit(4096);
    ASSERT_TRUE(limit.ok());
    try {
      write_file_atomic(p, std::string(10000, 'x'));
      FAIL() << "a write past the file size limit did not throw";
    } catch (const IoError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("cannot write '" + p + "'", 0), 0u) << what;  // the file meant first
      EXPECT_NE(what.find(std::strerror(EFBIG)), std::string::npos) << what;
      EXPECT_NE(what.find("is left as it was"), std::string::npos) << what;
    }
  }
  EXPECT_EQ(slurp(p), "the previous frame");
  EXPECT_FALSE(fs::exists(p + ".tmp"));
}

TEST_F(AtomicFile, AppendCutShortByAFullDiskLeavesWholeLinesOnly) {
  const std::string p = path("series.csv");
  append_line(p, "time_s,x_m");
  for (int i = 0; i < 40; ++i) append_line(p, std::to_string(i) + "," + std::string(90, '7'));
  const std::string before = slurp(p);
  ASSERT_LT(before.size(), 4000u);
  {
    FileSizeLimit limit(4000);  // room for part of the next line only
    ASSERT_TRUE(limit.ok());
    try {
      append_line(p, "40," + std::string(500, '7'));
      FAIL() << "an append past the file size limit did not throw";
    } catch (const IoError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("cannot append to '" + p + "'"), std::string::npos) << what;
      EXPECT_NE(what.find(std::strerror(EFBIG)), std::string::npos) << what;
    }
  }
  EXPECT_EQ(slurp(p), before);  // not a byte of the half line
  append_line(p, "41,1");       // and the next append starts on its own line
  EXPECT_EQ(slurp(p), before + "41,1\n");
}

TEST_F(AtomicFile, AppendLineAddsNewlineOnce) {
  const std::string p = path("lines.txt");
  append_line(p, "a,b");
  append_line(p, "1,2\n");
  EXPECT_EQ(slurp(p), "a,b\n1,2\n");
}

// ---------------------------------------------------------------------------------------------
using VtuWriter = TempDir;

TEST_F(VtuWriter, AppendedBlocksDecodeBitForBit2D) {
  const ParticleSet<2> ps = sample_particles<2>(37);
  std::vector<double> speed(37), phi(37);
  for (size_t i = 0; i < 37; ++i) {
    speed[i] = ps.u[i].norm();
    phi[i] = std::sqrt(static_cast<double>(i)) / 7.0;
  }
  const double time = 0.1 + 1.0 / 3.0;
  const std::string p = path("particles_000001.vtu");
  write_vtu<2>(p, ps, time, nullptr, {{"speed_m_s", &speed}, {"phi", &phi}});
  EXPECT_FALSE(fs::exists(p + ".tmp"));

  const std::string text = slurp(p);
  EXPECT_EQ(text.rfind("<?xml version=\"1.0\"?>", 0), 0u);
  EXPECT_NE(text.find("type=\"UnstructuredGrid\""), std::string::npos);
  EXPECT_NE(text.find("header_type=\"UInt64\""), std::string::npos);
  EXPECT_NE(text.find("NumberOfPoints=\"37\" NumberOfCells=\"37\""), std::string::npos);
  EXPECT_EQ(text.substr(text.size() - 11), "</VTKFile>\n");

  const Vtu v = parse_vtu(text);
  EXPECT_EQ(v.blocks_size, v.appended_size) << "blocks must tile the appended section";
  const std::map<std::string, std::pair<std::string, int>> expected = {
      {"TimeValue", {"Float64", 1}},  {"Points", {"Float64", 3}},
      {"id", {"Int64", 1}},           {"kind", {"UInt8", 1}},
      {"material", {"Int16", 1}},     {"velocity", {"Float64", 3}},
      {"pressure", {"Float64", 1}},   {"number_density", {"Float64", 1}},
      {"free_surface", {"UInt8", 1}}, {"speed_m_s", {"Float64", 1}},
      {"phi", {"Float64", 1}},        {"connectivity", {"Int64", 1}},
      {"offsets", {"Int64", 1}},      {"types", {"UInt8", 1}}};
  ASSERT_EQ(v.arrays.size(), expected.size());
  for (const auto& [name, tc] : expected) {
    ASSERT_TRUE(v.arrays.count(name)) << name;
    EXPECT_EQ(v.arrays.at(name).type, tc.first) << name;
    EXPECT_EQ(v.arrays.at(name).components, tc.second) << name;
  }
  // TimeValue is field data, the rest point data / points / cells.
  const size_t fd = v.header.find("<FieldData>"), fd_end = v.header.find("</FieldData>");
  const size_t tv = v.header.find("Name=\"TimeValue\"");
  EXPECT_TRUE(fd < tv && tv < fd_end);
  EXPECT_NE(v.header.find("NumberOfTuples=\"1\""), std::string::npos);

  const auto t = values<double>(v.arrays.at("TimeValue"));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_TRUE(same_bits(t[0], time));

  const auto x = values<double>(v.arrays.at("Points"));
  const auto u = values<double>(v.arrays.at("velocity"));
  const auto pr = values<double>(v.arrays.at("pressure"));
  const auto n = values<double>(v.arrays.at("number_density"));
  const auto id = values<std::int64_t>(v.arrays.at("id"));
  const auto kind = values<std::uint8_t>(v.arrays.at("kind"));
  const auto mat = values<std::int16_t>(v.arrays.at("material"));
  const auto fs_ = values<std::uint8_t>(v.arrays.at("free_surface"));
  const auto sp = values<double>(v.arrays.at("speed_m_s"));
  ASSERT_EQ(x.size(), 3u * 37);
  ASSERT_EQ(pr.size(), 37u);
  for (size_t i = 0; i < 37; ++i) {
    EXPECT_TRUE(same_bits(x[3 * i], ps.x[i][0])) << i;
    EXPECT_TRUE(same_bits(x[3 * i + 1], ps.x[i][1])) << i;
    EXPECT_TRUE(same_bits(x[3 * i + 2], 0.0)) << i;
    EXPECT_TRUE(same_bits(u[3 * i], ps.u[i][0])) << i;
    EXPECT_TRUE(same_bits(u[3 * i + 1], ps.u[i][1])) << i;
    EXPECT_TRUE(same_bits(u[3 * i + 2], 0.0)) << i;
    EXPECT_TRUE(same_bits(pr[i], ps.p[i])) << i;
    EXPECT_TRUE(same_bits(n[i], ps.n[i])) << i;
    EXPECT_TRUE(same_bits(sp[i], speed[i])) << i;
    EXPECT_EQ(id[i], ps.id[i]);
    EXPECT_EQ(kind[i], static_cast<std::uint8_t>(ps.kind[i]));
    EXPECT_EQ(mat[i], ps.material[i]);
    EXPECT_EQ(fs_[i], ps.surface[i]);
  }
  EXPECT_TRUE(std::signbit(pr[0])) << "negative zero kept";

  const auto conn = values<std::int64_t>(v.arrays.at("connectivity"));
  const auto offs = values<std::int64_t>(v.arrays.at("offsets"));
  const auto types = values<std::uint8_t>(v.arrays.at("types"));
  ASSERT_EQ(conn.size(), 37u);
  for (size_t i = 0; i < 37; ++i) {
    EXPECT_EQ(conn[i], static_cast<std::int64_t>(i));
    EXPECT_EQ(offs[i], static_cast<std::int64_t>(i + 1));
    EXPECT_EQ(types[i], 1u) << "VTK_VERTEX";
  }
}

TEST_F(VtuWriter, SubsetWritesOnlyThoseParticlesIn3D) {
  const ParticleSet<3> ps = sample_particles<3>(20);
  std::vector<double> extra(20);
  for (size_t i = 0; i < 20; ++i) extra[i] = 0.5 * static_cast<double>(i);
  const std::vector<Index> subset{17, 2, 9};
  write_vtu<3>(path("s.vtu"), ps, 2.0, &subset, {{"e", &extra}});
  const Vtu v = parse_vtu(slurp(path("s.vtu")));
  EXPECT_NE(v.header.find("NumberOfPoints=\"3\""), std::string::npos);
  const auto x = values<double>(v.arrays.at("Points"));
  const auto pr = values<double>(v.arrays.at("pressure"));
  const auto id = values<std::int64_t>(v.arrays.at("id"));
  const auto e = values<double>(v.arrays.at("e"));
  ASSERT_EQ(x.size(), 9u);
  ASSERT_EQ(pr.size(), 3u);
  for (size_t r = 0; r < 3; ++r) {
    const size_t i = static_cast<size_t>(subset[r]);
    for (int d = 0; d < 3; ++d) EXPECT_TRUE(same_bits(x[3 * r + d], ps.x[i][d]));
    EXPECT_TRUE(same_bits(pr[r], ps.p[i]));
    EXPECT_EQ(id[r], ps.id[i]);
    EXPECT_EQ(e[r], extra[i]);
  }
}

TEST_F(VtuWriter, EmptySetIsAValidFile) {
  const ParticleSet<2> ps;
  write_vtu<2>(path("empty.vtu"), ps, 0.0);
  const Vtu v = parse_vtu(slurp(path("empty.vtu")));
  EXPECT_NE(v.header.find("NumberOfPoints=\"0\""), std::string::npos);
  EXPECT_TRUE(v.arrays.at("Points").bytes.empty());
  EXPECT_EQ(v.blocks_size, v.appended_size);
}

TEST_F(VtuWriter, RejectsBadSubsetAndExtraScalars) {
  const ParticleSet<2> ps = sample_particles<2>(5);
  const std::vector<Index> bad{0, 5};
  EXPECT_THROW(write_vtu<2>(path("a.vtu"), ps, 0.0, &bad), std::logic_error);
  const std::vector<double> short_field(4, 1.0), field(5, 1.0);
  EXPECT_THROW(write_vtu<2>(path("a.vtu"), ps, 0.0, nullptr, {{"f", &short_field}}),
               std::logic_error);
  EXPECT_THROW(write_vtu<2>(path("a.vtu"), ps, 0.0, nullptr, {{"pressure", &field}}),
               std::logic_error);
  EXPECT_THROW(write_vtu<2>(path("a.vtu"), ps, 0.0, nullptr, {{"f", nullptr}}), std::logic_error);
  EXPECT_FALSE(fs::exists(path("a.vtu")));
  EXPECT_THROW(write_vtu<2>("/nonexistent/dir/a.vtu", ps, 0.0), IoError);
}

// ---------------------------------------------------------------------------------------------
using Pvd = TempDir;

TEST_F(Pvd, ListsTimesInOrderAndLoadRoundTrips) {
  PvdWriter w(dir_.string());
  const std::vector<double> times{0.0, 0.05, 0.1, 1.0 / 3.0, 0.1 + 0.2 + 1.0};
  for (size_t k = 0; k < times.size(); ++k)
    w.add(times[k], "particles_00000" + std::to_string(k) + ".vtu");
  const std::string p = path("particles.pvd");
  EXPECT_EQ(w.path(), p);
  EXPECT_FALSE(fs::exists(p + ".tmp"));
  const std::string text = slurp(p);
  EXPECT_NE(text.find("type=\"Collection\""), std::string::npos);
  size_t last = 0;
  for (size_t k = 0; k < times.size(); ++k) {
    const std::string file = "file=\"particles_00000" + std::to_string(k) + ".vtu\"";
    const size_t at = text.find(file);
    ASSERT_NE(at, std::string::npos) << file;
    EXPECT_GT(at, last) << "entries in time order";
    last = at;
  }
  EXPECT_NE(text.find("timestep=\"0.3333333333333333\""), std::string::npos) << text;

  PvdWriter r(dir_.string());
  EXPECT_TRUE(r.load_existing());
  ASSERT_EQ(r.entries().size(), times.size());
  for (size_t k = 0; k < times.size(); ++k) {
    EXPECT_TRUE(same_bits(r.entries()[k].first, times[k])) << k;
    EXPECT_EQ(r.entries()[k].second, w.entries()[k].second);
  }
}

TEST_F(Pvd, TruncateAfterDropsLaterFramesAndRewrites) {
  PvdWriter w(dir_.string(), "run");
  w.add(0.0, "a.vtu");
  w.add(0.05, "b & \"c\".vtu");
  w.add(0.1, "d.vtu");
  EXPECT_THROW(w.add(0.1, "e.vtu"), std::logic_error);
  EXPECT_THROW(w.add(0.07, "e.vtu"), std::logic_error);
  w.truncate_after(0.1);  // a frame at the restart time itself is kept
  ASSERT_EQ(w.entries().size(), 3u);
  w.truncate_after(0.07);
  ASSERT_EQ(w.entries().size(), 2u);
  PvdWriter r(dir_.string(), "run");
  ASSERT_TRUE(r.load_existing());
  ASSERT_EQ(r.entries().size(), 2u);
  EXPECT_EQ(r.entries()[1].second, "b & \"c\".vtu");
  r.add(0.075, "e.vtu");  // the restarted run carries on
  EXPECT_EQ(r.entries().back().second, "e.vtu");
  EXPECT_EQ(lines_of(slurp(path("run.pvd"))).size(), 8u);  // xml, VTKFile, Collection, 3, 2
}

TEST_F(Pvd, FailedAddKeepsTheEntriesOfTheFile) {
  PvdWriter pvd(dir_);
  pvd.add(0.0, "particles_000000.vtu");
  const std::string before = slurp(pvd.path());
  fs::create_directories(pvd.path() + ".tmp/x");  // the temporary file cannot be created
  EXPECT_THROW(pvd.add(0.1, "particles_000001.vtu"), IoError);
  ASSERT_EQ(pvd.entries().size(), 1u);
  EXPECT_EQ(pvd.entries().back().second, "particles_000000.vtu");
  EXPECT_EQ(slurp(pvd.path()), before);
  fs::remove_all(pvd.path() + ".tmp");
  pvd.add(0.1, "particles_000001.vtu");  // goes on where it stopped
  EXPECT_EQ(pvd.entries().size(), 2u);
}

TEST_F(Pvd, LoadExistingWithoutFileIsEmptyAndBadFileThrows) {
  PvdWriter w(dir_.string());
  EXPECT_FALSE(w.load_existing());
  EXPECT_TRUE(w.entries().empty());
  write_file_atomic(path("particles.pvd"),
                    "<VTKFile type=\"Collection\"><Collection>"
                    "<DataSet timestep=\"abc\" file=\"x.vtu\"/>");
  EXPECT_THROW(w.load_existing(), IoError);
}

// ---------------------------------------------------------------------------------------------
using Csv = TempDir;

TEST_F(Csv, HeaderOnceAndOneLinePerRowWithExactValues) {
  const std::string p = path("series.csv");
  CsvSeries s(p, {"time_s", "dt_s", "front_x_m"});
  const std::vector<std::vector<double>> rows{
      {0.0, 1e-4, 0.15}, {1e-4, 1.0 / 3.0, 0.150000001}, {2e-4, 1e-300, -2.5e17}};
  for (const auto& r : rows) s.row(r);
  EXPECT_THROW(s.row({1.0, 2.0}), std::logic_error);
  const auto lines = lines_of(slurp(p));
  ASSERT_EQ(lines.size(), 1 + rows.size());
  EXPECT_EQ(lines[0], "time_s,dt_s,front_x_m");
  for (size_t k = 0; k < rows.size(); ++k) {
    std::istringstream in(lines[k + 1]);
    std::string cell;
    size_t c = 0;
    while (std::getline(in, cell, ',')) {
      ASSERT_LT(c, rows[k].size());
      EXPECT_TRUE(same_bits(std::strtod(cell.c_str(), nullptr), rows[k][c])) << cell;
      ++c;
    }
    EXPECT_EQ(c, rows[k].size());
  }
}

TEST_F(Csv, AppendContinuesAfterRestartAndChecksHeader) {
  const std::string p = path("series.csv");
  {
    CsvSeries s(p, {"time_s", "x_m"});
    s.row({0.0, 1.0});
    s.row({0.1, 2.0});
    s.row({0.2, 3.0});
  }
  append_line(p, "0.3,4");  // pretend a crash cut the next row short ...
  {
    std::ofstream f(p, std::ios::app);
    f << "0.4,";
  }
  {
    CsvSeries s(p, {"time_s", "x_m"}, true);  // ... the partial row is dropped
    EXPECT_EQ(slurp(p), "time_s,x_m\n0,1\n0.1,2\n0.2,3\n0.3,4\n");
    s.truncate_after(0.2);
    EXPECT_EQ(lines_of(slurp(p)).size(), 4u);  // the row at the restart time itself is kept
    s.truncate_after(0.1);
    s.row({0.15, 9.0});
  }
  EXPECT_EQ(slurp(p), "time_s,x_m\n0,1\n0.1,2\n0.15,9\n");
  EXPECT_THROW(CsvSeries(p, {"time_s", "y_m"}, true), IoError);
  EXPECT_THROW(CsvSeries(p, {"x_m", "time_s"}), std::logic_error);
  EXPECT_THROW(CsvSeries(p, {"time_s", "a,b"}), std::logic_error);
  EXPECT_THROW(CsvSeries(p, {"time_s", "a", "a"}), std::logic_error);
  CsvSeries fresh(p, {"time_s", "y_m"});  // without append the file starts over
  EXPECT_EQ(slurp(p), "time_s,y_m\n");
  EXPECT_THROW(CsvSeries("/nonexistent/dir/series.csv", {"time_s"}), IoError);
}

// A restart by a version that writes more columns: a series whose header is the first of the
// new columns is continued, its rows padded with nan (a partial last row dropped); a header
// that only shares a prefix of a name, or has columns the new one lacks, is refused.
TEST_F(Csv, AppendToASeriesOfFewerColumnsPadsItsRows) {
  const std::string p = path("series.csv");
  write_file_atomic(p, "time_s,x_m\n0,1\n0.1,2\n0.2,");
  {
    CsvSeries s(p, {"time_s", "x_m", "y_m", "z_m"}, true);
    EXPECT_EQ(slurp(p), "time_s,x_m,y_m,z_m\n0,1,nan,nan\n0.1,2,nan,nan\n");
    s.row({0.2, 3.0, 4.0, 5.0});
  }
  EXPECT_EQ(lines_of(slurp(p)).back(), "0.2,3,4,5");
  write_file_atomic(p, "time_s,x\n0,1\n");
  EXPECT_THROW(CsvSeries(p, {"time_s", "x_m", "y_m"}, true), IoError);
  write_file_atomic(p, "time_s,x_m,w_m\n0,1,2\n");
  EXPECT_THROW(CsvSeries(p, {"time_s", "x_m"}, true), IoError);
}

// ---------------------------------------------------------------------------------------------
TEST(JsonDump, EscapesQuotesNewlinesAndControlCharacters) {
  EXPECT_EQ(json_quote("say \"hi\"\nback\\slash\ttab\r\x01"),
            "\"say \\\"hi\\\"\\nback\\\\slash\\ttab\\r\\u0001\"");
  EXPECT_EQ(json_quote("caf\xc3\xa9 \xe2\x82\xac"), "\"caf\xc3\xa9 \xe2\x82\xac\"");
  EXPECT_EQ(json_quote("bad \xff byte"), "\"bad \\ufffd byte\"");
  EXPECT_EQ(Json("a\"b").dump(), "\"a\\\"b\"");
}

TEST(JsonDump, NestedObjectsPrettyAndCompact) {
  Json j = Json::object();
  j.set("name", "dam \"break\"").set("threads", 8).set("ok", true).set("none", nullptr);
  j["derived"].set("n0", 6.5).set("l0_m", 0.005);
  j["warnings"] = Json::array();
  j["warnings"].push("line1\nline2").push(3);
  j["empty"] = Json::object();
  j["nan"] = std::nan("");
  j["big"] = std::int64_t{9007199254740993};
  j["command"] = std::vector<std::string>{"talus", "run"};
  j.set("threads", 4);  // replaced in place, order kept
  EXPECT_EQ(j.dump(-1),
            "{\"name\":\"dam \\\"break\\\"\",\"threads\":4,\"ok\":true,\"none\":null,"
            "\"derived\":{\"n0\":6.5,\"l0_m\":0.005},\"warnings\":[\"line1\\nline2\",3],"
            "\"empty\":{},\"nan\":null,\"big\":9007199254740993,"
            "\"command\":[\"talus\",\"run\"]}");
  EXPECT_EQ(j["derived"].dump(2), "{\n  \"n0\": 6.5,\n  \"l0_m\": 0.005\n}");
  EXPECT_EQ(Json::array().dump(), "[]");
  const std::string pretty = j.dump();
  EXPECT_NE(pretty.find("\n  \"derived\": {\n    \"n0\": 6.5,"), std::string::npos) << pretty;
  Json arr = Json::array();
  EXPECT_THROW(arr.set("k", 1), std::logic_error);
  Json num = 1.5;
  EXPECT_THROW(num.push(1), std::logic_error);
}
