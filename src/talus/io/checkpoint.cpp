#include "talus/io/checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>

#include "talus/core/error.hpp"
#include "talus/io/atomic_file.hpp"

namespace fs = std::filesystem;

namespace talus::io {

namespace {

constexpr char kMagic[8] = {'T', 'A', 'L', 'U', 'S', 'C', 'K', 'P'};

std::uint64_t fnv1a(const char* p, size_t n) {
  std::uint64_t h = 1469598103934665603ULL;
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(p[i]);
    h *= 1099511628211ULL;
  }
  return h;
}

class Writer {
 public:
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod<std::uint64_t>(v.size());
    if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  std::string out;
};

class Reader {
 public:
  Reader(const std::string& b, size_t begin, size_t end, const std::string& what)
      : b_(b), pos_(begin), end_(end), what_(what) {}
  template <class T>
  T pod() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> vec() {
    const auto n = pod<std::uint64_t>();
    if (n > (end_ - pos_) / sizeof(T)) fail("an array is longer than the file");
    std::vector<T> v(static_cast<size_t>(n));
    // Eigen vectors are plain arrays of doubles; copy through a byte pointer.
    if (n) std::memcpy(static_cast<void*>(v.data()), b_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  void need(size_t n) const {
    if (end_ - pos_ < n) fail("truncated");
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw IoError(fmt::format("checkpoint {}: {}", what_, why));
  }
  size_t pos() const { return pos_; }

 private:
  const std::string& b_;
  size_t pos_, end_;
  std::string what_;
};

}  // namespace

template <int D>
std::string encode_checkpoint(const SimState<D>& s) {
  Writer w;
  const auto& p = s.particles;
  w.pod(s.time);
  w.pod(s.dt);
  w.pod<std::int64_t>(s.steps);
  w.pod<std::int64_t>(s.lost);
  w.vec(p.x);
  w.vec(p.u);
  w.vec(p.p);
  w.vec(p.n);
  w.vec(p.kind);
  w.vec(p.material);
  w.vec(p.surface);
  w.vec(p.id);
  w.vec(s.u_prev);
  w.vec(s.accel_prev);
  w.vec(s.pressure_acc);
  w.vec(s.driver);
  w.vec(s.friction_keys);
  w.vec(s.friction_forces);
  w.vec(s.x_listed);
  std::string out(kMagic, 8);
  Writer h;
  h.pod<std::uint32_t>(kCheckpointVersion);
  h.pod<std::uint32_t>(D);
  h.pod<std::uint64_t>(w.out.size());
  out += h.out;
  out += w.out;
  const std::uint64_t sum = fnv1a(out.data(), out.size());
  out.append(reinterpret_cast<const char*>(&sum), 8);
  return out;
}

template <int D>
SimState<D> decode_checkpoint(const std::string& b, const std::string& what) {
  Reader head(b, 0, b.size(), what);
  head.need(8 + 4 + 4 + 8 + 8);
  if (std::memcmp(b.data(), kMagic, 8) != 0) head.fail("not a Talus checkpoint (bad magic)");
  Reader r(b, 8, b.size(), what);
  const auto version = r.pod<std::uint32_t>();
  const auto dim = r.pod<std::uint32_t>();
  const auto payload = r.pod<std::uint64_t>();
  if (version != kCheckpointVersion)
    r.fail(fmt::format("version {}, this talus reads version {}", version, kCheckpointVersion));
  if (dim != static_cast<std::uint32_t>(D)) r.fail(fmt::format("{}D, the case is {}D", dim, D));
  const size_t body = 8 + 4 + 4 + 8;
  if (payload > b.size() || b.size() - body - 8 != payload)
    r.fail(fmt::format("truncated: {} bytes, expected {}", b.size(), body + payload + 8));
  std::uint64_t sum;
  std::memcpy(&sum, b.data() + body + payload, 8);
  if (sum != fnv1a(b.data(), body + payload)) r.fail("corrupted (checksum mismatch)");
  Reader p(b, body, body + payload, what);
  SimState<D> s;
  s.time = p.pod<double>();
  s.dt = p.pod<double>();
  s.steps = static_cast<long>(p.pod<std::int64_t>());
  s.lost = static_cast<long>(p.pod<std::int64_t>());
  auto& ps = s.particles;
  ps.x = p.vec<Vec<D>>();
  ps.u = p.vec<Vec<D>>();
  ps.p = p.vec<Real>();
  ps.n = p.vec<Real>();
  ps.kind = p.vec<Kind>();
  ps.material = p.vec<std::int16_t>();
  ps.surface = p.vec<std::uint8_t>();
  ps.id = p.vec<std::int64_t>();
  s.u_prev = p.vec<Vec<D>>();
  s.accel_prev = p.vec<Vec<D>>();
  s.pressure_acc = p.vec<Vec<D>>();
  s.driver = p.vec<double>();
  s.friction_keys = p.vec<std::uint64_t>();
  s.friction_forces = p.vec<Vec<D>>();
  if (s.friction_keys.size() != s.friction_forces.size())
    p.fail("friction warm-start keys and forces of different lengths");
  s.x_listed = p.vec<Vec<D>>();
  const size_t n = ps.x.size();
  if (!s.x_listed.empty() && s.x_listed.size() != n)
    p.fail("neighbour-list positions of another length than the particles");
  if (ps.u.size() != n || ps.p.size() != n || ps.n.size() != n || ps.kind.size() != n ||
      ps.material.size() != n || ps.surface.size() != n || ps.id.size() != n)
    p.fail("particle arrays of different lengths");
  return s;
}

template <int D>
std::string write_checkpoint(const std::string& dir, const SimState<D>& s, int keep) {
  const std::string folder = dir + "/checkpoints";
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw IoError(fmt::format("cannot create {}: {}", folder, ec.message()));
  const std::string path = fmt::format("{}/checkpoint_{:09}.bin", folder, s.steps);
  write_file_atomic(path, encode_checkpoint(s));
  std::vector<std::string> all;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.path().extension() == ".bin") all.push_back(e.path().string());
  std::sort(all.begin(), all.end());
  for (size_t k = 0; k + static_cast<size_t>(keep) < all.size(); ++k) fs::remove(all[k], ec);
  return path;
}

template <int D>
std::optional<SimState<D>> read_latest_checkpoint(const std::string& dir,
                                                  std::vector<std::string>* skipped,
                                                  std::string* path) {
  const std::string folder = dir + "/checkpoints";
  std::error_code ec;
  std::vector<std::string> all;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.path().extension() == ".bin") all.push_back(e.path().string());
  std::sort(all.rbegin(), all.rend());
  for (const auto& f : all) {
    try {
      auto s = decode_checkpoint<D>(read_file(f), f);
      if (path) *path = f;
      return s;
    } catch (const IoError& e) {
      if (skipped) skipped->push_back(e.what());
    }
  }
  return std::nullopt;
}

template std::string encode_checkpoint<2>(const SimState<2>&);
template std::string encode_checkpoint<3>(const SimState<3>&);
template SimState<2> decode_checkpoint<2>(const std::string&, const std::string&);
template SimState<3> decode_checkpoint<3>(const std::string&, const std::string&);
template std::string write_checkpoint<2>(const std::string&, const SimState<2>&, int);
template std::string write_checkpoint<3>(const std::string&, const SimState<3>&, int);
template std::optional<SimState<2>> read_latest_checkpoint<2>(const std::string&,
                                                              std::vector<std::string>*,
                                                              std::string*);
template std::optional<SimState<3>> read_latest_checkpoint<3>(const std::string&,
                                                              std::vector<std::string>*,
                                                              std::string*);

}  // namespace talus::io
