#include "talus/io/case_reader.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <type_traits>
#include <variant>

#include "talus/core/error.hpp"

namespace talus::io {

using config::Block;
using config::Case;
using config::Kind;
using config::Material;
using config::Numerics;
using config::Tank;

namespace {

// ---------------------------------------------------------------------------------------------
// Enumerated options: the words are config::to_string of these values.

template <class E>
struct Words;
template <>
struct Words<Kind> {  // dummy is not a user-facing kind
  static constexpr std::array values{Kind::Fluid, Kind::Solid, Kind::Wall};
};
template <>
struct Words<config::SourceTerm> {
  static constexpr std::array values{config::SourceTerm::Mixed, config::SourceTerm::Density};
};
template <>
struct Words<config::DensityAt> {
  static constexpr std::array values{config::DensityAt::StepStart, config::DensityAt::Predicted};
};
template <>
struct Words<config::Gradient> {
  static constexpr std::array values{config::Gradient::Corrected, config::Gradient::Standard};
};
template <>
struct Words<config::CompressibilityRhs> {
  static constexpr std::array values{config::CompressibilityRhs::PreviousPressure,
                                     config::CompressibilityRhs::None};
};
template <>
struct Words<config::OnTrouble> {
  static constexpr std::array values{config::OnTrouble::Stop, config::OnTrouble::Warn};
};
template <>
struct Words<config::Preconditioner> {
  static constexpr std::array values{config::Preconditioner::Jacobi,
                                     config::Preconditioner::IncompleteCholesky,
                                     config::Preconditioner::ModifiedIncompleteCholesky,
                                     config::Preconditioner::Amg, config::Preconditioner::Auto};
};

template <>
struct Words<config::Strip> {
  static constexpr std::array values{config::Strip::Hat, config::Strip::Sharp};
};
template <>
struct Words<config::FrictionStage> {
  static constexpr std::array values{
      config::FrictionStage::Predicted, config::FrictionStage::PredictedWithoutGravity,
      config::FrictionStage::PredictedWithPressure, config::FrictionStage::Corrected,
      config::FrictionStage::Projected};
};

template <>
struct Words<config::PairLoad> {
  static constexpr std::array values{config::PairLoad::Upper, config::PairLoad::Average,
                                     config::PairLoad::Isotropic, config::PairLoad::Pressure};
};

template <>
struct Words<config::FrictionOrdering> {
  static constexpr std::array values{config::FrictionOrdering::Height,
                                     config::FrictionOrdering::Index};
};

template <class E>
std::vector<std::string> words_of() {
  std::vector<std::string> w;
  for (E v : Words<E>::values) w.emplace_back(config::to_string(v));
  return w;
}

std::string join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string s;
  for (const auto& x : v) {
    if (!s.empty()) s += sep;
    s += x;
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Where a message points: the case file at a line, or the rank-th --set override.

struct Where {
  int rank = 0;  // 0: the file; k >= 1: the k-th override
  int line = 1;  // 1-based, file only
};

bool covers(const std::string& prefix, const std::string& path) {
  if (prefix.empty()) return true;
  return path == prefix ||
         (path.size() > prefix.size() && path.compare(0, prefix.size(), prefix) == 0 &&
          path[prefix.size()] == '.');
}

std::string parent_path(const std::string& path) {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? std::string() : path.substr(0, dot);
}

// A node as it appears in a message: 'text' (flow style for lists and maps), or nothing.
std::string found(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  std::string s;
  if (n.IsScalar()) {
    s = n.Tag() == "!" ? "\"" + n.Scalar() + "\"" : n.Scalar();
  } else {
    YAML::Emitter e;
    e.SetSeqFormat(YAML::Flow);
    e.SetMapFormat(YAML::Flow);
    e << n;
    s = e.c_str();
  }
  std::replace(s.begin(), s.end(), '\n', ' ');
  if (s.size() > 80) s = s.substr(0, 77) + "...";
  return "'" + s + "'";
}

class Context {
 public:
  explicit Context(std::string file) : file_(std::move(file)) {}

  int dimension = 0;  // 0 until read (vectors then take 2 or 3 components)

  void add_override(std::string path, int rank) { overrides_.emplace_back(std::move(path), rank); }

  // The location of path: the most specific override covering it, else node's line, else
  // fallback.
  Where locate(const std::string& path, const YAML::Node* node, Where fallback) const {
    int rank = 0;
    std::size_t len = 0;
    for (const auto& [p, r] : overrides_) {
      if (covers(p, path) && (rank == 0 || p.size() >= len)) {
        rank = r;
        len = p.size();
      }
    }
    if (rank > 0) return {rank, 0};
    if (node && node->IsDefined() && node->Mark().line >= 0) return {0, node->Mark().line + 1};
    return fallback;
  }

  void record(const std::string& path, Where w) { where_.emplace(path, w); }

  // Recorded location of path or of its nearest recorded ancestor.
  Where where_of(const std::string& path) const {
    for (std::string p = path;; p = parent_path(p)) {
      if (auto it = where_.find(p); it != where_.end()) return locate(path, nullptr, it->second);
      if (p.empty()) return locate(path, nullptr, Where{});
    }
  }

  void error(Where w, const std::string& path, const std::string& found_text,
             const std::string& expected) {
    const std::string loc =
        w.rank > 0 ? fmt::format("--set:{}", w.rank) : fmt::format("{}:{}", file_, w.line);
    messages_.push_back({w, fmt::format("{}: {}: found {}, expected {}", loc,
                                        path.empty() ? "(case)" : path, found_text, expected)});
    failed_.insert(path);
  }
  // A plain message (syntax errors, malformed overrides).
  void error_text(Where w, const std::string& text) {
    const std::string loc =
        w.rank > 0 ? fmt::format("--set:{}", w.rank) : fmt::format("{}:{}", file_, w.line);
    messages_.push_back({w, loc + ": " + text});
  }
  // Marks path as unreadable without a message (its value came from another, failed key).
  void suppress(const std::string& path) { failed_.insert(path); }

  // Whether an issue about these paths is a consequence of an error already reported.
  bool already_failed(const config::Issue& issue) const {
    auto related = [&](const std::string& p) {
      for (const auto& f : failed_) {
        if (covers(f, p) || covers(p, f)) return true;
      }
      return false;
    };
    if (related(issue.path)) return true;
    return std::any_of(issue.inputs.begin(), issue.inputs.end(), related);
  }

  bool has_errors() const { return !messages_.empty(); }

  // File messages by line, then overrides in order.
  std::vector<std::string> messages() const {
    auto sorted = messages_;
    std::stable_sort(sorted.begin(), sorted.end(), [](const Msg& a, const Msg& b) {
      return a.w.rank != b.w.rank ? a.w.rank < b.w.rank : a.w.line < b.w.line;
    });
    std::vector<std::string> out;
    for (auto& m : sorted) out.push_back(std::move(m.text));
    return out;
  }

  const std::string& file() const { return file_; }

 private:
  struct Msg {
    Where w;
    std::string text;
  };
  std::string file_;
  std::vector<std::pair<std::string, int>> overrides_;
  std::map<std::string, Where> where_;
  std::set<std::string> failed_;
  std::vector<Msg> messages_;
};

// A value to read: its node, key path and location.
struct Item {
  YAML::Node node;
  std::string path;
  Where where;
};

// ---------------------------------------------------------------------------------------------
// Scalars. Quoted scalars are strings: "1.5" is not a number.

bool plain_scalar(const YAML::Node& n, std::string& text) {
  if (!n.IsDefined() || !n.IsScalar()) return false;
  const std::string& tag = n.Tag();  // "?": plain, "!": quoted; explicit tags must fit
  if (tag != "?" && tag != "tag:yaml.org,2002:float" && tag != "tag:yaml.org,2002:int" &&
      tag != "tag:yaml.org,2002:bool") {
    return false;
  }
  text = n.Scalar();
  return true;
}

bool parse_double(const YAML::Node& n, double& out) {
  std::string t;
  if (!plain_scalar(n, t) || t.empty()) return false;
  const char* b = t.data();
  const char* e = t.data() + t.size();
  if (*b == '+') ++b;
  double v = 0.0;
  const auto r = std::from_chars(b, e, v, std::chars_format::general);
  if (r.ec != std::errc() || r.ptr != e || !std::isfinite(v)) return false;
  out = v;
  return true;
}

bool parse_integer(const YAML::Node& n, long long& out) {
  std::string t;
  if (!plain_scalar(n, t) || t.empty()) return false;
  const char* b = t.data();
  const char* e = t.data() + t.size();
  if (*b == '+') ++b;
  long long v = 0;
  const auto r = std::from_chars(b, e, v, 10);
  if (r.ec != std::errc() || r.ptr != e) return false;
  out = v;
  return true;
}

std::string describe(const Context&, const double&) {
  return "a number";
}
std::string describe(const Context&, const int&) {
  return "an integer";
}
[[maybe_unused]] std::string describe(const Context&, const long&) {
  return "an integer";
}
[[maybe_unused]] std::string describe(const Context&, const bool&) {
  return "true or false";
}
std::string describe(const Context&, const std::string&) {
  return "a string";
}
std::string describe(const Context& cx, const std::array<double, 3>&) {
  return cx.dimension == 0
             ? std::string("a list of 2 or 3 numbers")
             : fmt::format("a list of {} numbers (dimension {})", cx.dimension, cx.dimension);
}
template <class E>
requires std::is_enum_v<E> std::string describe(const Context&, const E&) {
  return "one of " + join(words_of<E>());
}
template <class T>
std::string describe(const Context& cx, const std::optional<T>&) {
  return describe(cx, T{});
}

std::string quoted_note(const YAML::Node& n) {
  return n.IsDefined() && n.IsScalar() && n.Tag() == "!" ? " (not a quoted string)" : "";
}

bool read_value(Context& cx, const Item& it, double& out) {
  if (parse_double(it.node, out)) return true;
  cx.error(it.where, it.path, found(it.node), "a number" + quoted_note(it.node));
  return false;
}

template <class I>
requires std::is_integral_v<I>
bool read_integer(Context& cx, const Item& it, I& out) {
  long long v = 0;
  if (parse_integer(it.node, v) && v >= std::numeric_limits<I>::min() &&
      v <= std::numeric_limits<I>::max()) {
    out = static_cast<I>(v);
    return true;
  }
  cx.error(it.where, it.path, found(it.node), "an integer" + quoted_note(it.node));
  return false;
}
bool read_value(Context& cx, const Item& it, int& out) {
  return read_integer(cx, it, out);
}
bool read_value(Context& cx, const Item& it, long& out) {
  return read_integer(cx, it, out);
}

bool read_value(Context& cx, const Item& it, bool& out) {
  std::string t;
  if (plain_scalar(it.node, t)) {
    if (t == "true" || t == "True" || t == "TRUE") {
      out = true;
      return true;
    }
    if (t == "false" || t == "False" || t == "FALSE") {
      out = false;
      return true;
    }
  }
  cx.error(it.where, it.path, found(it.node), "true or false");
  return false;
}

bool read_value(Context& cx, const Item& it, std::string& out) {
  if (it.node.IsDefined() && it.node.IsScalar()) {
    out = it.node.Scalar();
    return true;
  }
  cx.error(it.where, it.path, found(it.node), "a string");
  return false;
}

// A point or vector: exactly `dimension` numbers; the third component is 0 in 2D.
bool read_value(Context& cx, const Item& it, std::array<double, 3>& out) {
  const YAML::Node& n = it.node;
  bool ok = n.IsDefined() && n.IsSequence();
  const std::size_t size = ok ? n.size() : 0;
  if (ok) {
    ok = cx.dimension == 0 ? (size == 2 || size == 3)
                           : size == static_cast<std::size_t>(cx.dimension);
  }
  std::array<double, 3> v{};
  for (std::size_t k = 0; ok && k < size; ++k) ok = parse_double(n[k], v[k]);
  if (!ok) {
    cx.error(it.where, it.path, found(n), describe(cx, v));
    return false;
  }
  out = v;
  return true;
}

template <class E>
requires std::is_enum_v<E>
bool read_value(Context& cx, const Item& it, E& out) {
  if (it.node.IsDefined() && it.node.IsScalar()) {
    for (E v : Words<E>::values) {
      if (it.node.Scalar() == config::to_string(v)) {
        out = v;
        return true;
      }
    }
  }
  std::string expected = describe(cx, out);
  if (it.node.IsDefined() && it.node.IsScalar()) {
    const std::string hint = config::closest(it.node.Scalar(), words_of<E>());
    if (!hint.empty()) expected += "; did you mean '" + hint + "'?";
  }
  cx.error(it.where, it.path, found(it.node), expected);
  return false;
}

template <class T>
bool read_value(Context& cx, const Item& it, std::optional<T>& out) {
  T v{};
  if (!read_value(cx, it, v)) return false;
  out = v;
  return true;
}

// ---------------------------------------------------------------------------------------------
// The schema-driven map reader: every key asked for (present or not) is known; whatever is left
// in the map when the reader is finished (or destroyed) is reported as an unknown key, with the
// closest known key as a hint. An inactive reader (its map missing or not a map, which has been
// reported already) reads nothing and reports nothing.

enum class Need { Required, Optional };

class MapReader {
 public:
  // The whole document.
  MapReader(Context& cx, const YAML::Node& root) : cx_(cx) {
    where_ = cx_.locate("", &root, Where{});
    cx_.record("", where_);
    if (root.IsDefined() && root.IsMap()) {
      init(root);
    } else {
      cx_.error(where_, "", found(root), "a map of case keys (dimension, particle_spacing, ...)");
    }
  }
  // The document root when YAML gave no node although the text is not blank (yaml-cpp reads
  // some malformed text as an empty document): the first line of content is shown instead.
  MapReader(Context& cx, const std::string& first_content, int line) : cx_(cx) {
    where_ = Where{0, line};
    cx_.record("", where_);
    cx_.error(where_, "", "'" + first_content + "'",
              "a map of case keys (dimension, particle_spacing, ...); is this YAML?");
  }

  // The map at parent's key. A missing or empty (null) optional map reads as empty.
  MapReader(MapReader& parent, const std::string& key, Need need)
      : cx_(parent.cx_), path_(parent.path_of(key)) {
    where_ = parent.where_;
    const auto it = parent.take(key);
    if (!it) {
      if (need == Need::Required && parent.active_) parent.missing(key, "a map");
      return;
    }
    where_ = it->where;
    if (it->node.IsNull() && need == Need::Optional) return;
    if (!it->node.IsMap()) {
      cx_.error(it->where, it->path, found(it->node), "a map");
      return;
    }
    init(it->node);
  }

  // A list item (see each()); inactive when node is not a map.
  MapReader(Context& cx, const YAML::Node& node, std::string path, Where where)
      : cx_(cx), path_(std::move(path)), where_(where) {
    if (node.IsDefined() && node.IsMap()) init(node);
  }

  MapReader(const MapReader&) = delete;
  MapReader& operator=(const MapReader&) = delete;
  ~MapReader() { finish(); }

  bool active() const { return active_; }
  const std::string& path() const { return path_; }
  Where where() const { return where_; }
  std::string path_of(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }

  bool has(const std::string& key) const {
    return std::any_of(entries_.begin(), entries_.end(),
                       [&](const Entry& e) { return e.key == key; });
  }

  // The value at key, now a known key; nullopt when absent.
  std::optional<Item> take(const std::string& key) {
    if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.push_back(key);
    std::optional<Item> out;
    for (auto& e : entries_) {
      if (e.key != key) continue;
      if (!out) out = Item{e.value, path_of(key), e.where};
      e.used = true;  // duplicates were reported when the map was read
    }
    return out;
  }

  // Reads key into out if present; out keeps its default otherwise. True when read.
  template <class T>
  bool optional(const std::string& key, T& out) {
    const auto it = take(key);
    return it && read_value(cx_, *it, out);
  }

  // Reads key into out; reports it when missing. `note` says more about what is expected.
  template <class T>
  bool required(const std::string& key, T& out, const std::string& note = "") {
    const auto it = take(key);
    if (!it) {
      if (active_) missing(key, describe(cx_, out) + note);
      return false;
    }
    return read_value(cx_, *it, out);
  }

  // A key that is valid in the schema but not here: an error when present.
  void forbid(const std::string& key, const std::string& why) {
    if (const auto it = take(key)) cx_.error(it->where, it->path, found(it->node), why);
  }

  void missing(const std::string& key, const std::string& expected) {
    const std::string p = path_of(key);
    cx_.error(cx_.locate(p, nullptr, where_), p, "nothing", expected + " (required)");
  }

  void fail(const Item& it, const std::string& expected) {
    cx_.error(it.where, it.path, found(it.node), expected);
  }

  // Calls f(MapReader& item, index) for every item of the list at key (an item that is not a map
  // is reported and passed as an inactive reader, so indices stay aligned). `what` names the
  // items, e.g. "materials". A missing or empty optional list is empty.
  template <class F>
  void each(const std::string& key, Need need, const std::string& what, F&& f) {
    const auto it = take(key);
    if (!it) {
      if (need == Need::Required && active_) missing(key, "a list of " + what);
      return;
    }
    const YAML::Node& seq = it->node;
    if (seq.IsNull() && need == Need::Optional) return;
    if (!seq.IsSequence()) {
      fail(*it, "a list of " + what);
      return;
    }
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const YAML::Node item = seq[i];
      const std::string p = it->path + "." + std::to_string(i);
      const Where w = cx_.locate(p, &item, it->where);
      cx_.record(p, w);
      if (!item.IsMap()) cx_.error(w, p, found(item), "a map (one of the " + what + ")");
      MapReader r(cx_, item, p, w);
      f(r, i);
    }
  }

  // Reports the keys nobody asked for. Called by the destructor if not called before.
  void finish() {
    if (finished_) return;
    finished_ = true;
    for (const auto& e : entries_) {
      if (e.used) continue;
      const std::string hint = config::closest(e.key, known_);
      const std::string where = path_.empty() ? "the case" : path_;
      cx_.error(e.where, e.path, "'" + e.key + "' (unknown key)",
                hint.empty() ? "a key of " + where + " (" + join(known_) + ")"
                             : "a key of " + where + "; did you mean '" + hint + "'?");
    }
  }

 private:
  struct Entry {
    std::string key;
    std::string path;
    YAML::Node value;
    Where where;
    bool used = false;
  };

  void init(const YAML::Node& map) {
    active_ = true;
    std::set<std::string> seen;
    for (const auto& kv : map) {
      const YAML::Node k = kv.first;  // copies: the iterator's pair is a temporary
      if (!k.IsScalar()) {
        cx_.error(cx_.locate(path_, &k, where_), path_, found(k), "keys that are plain words");
        continue;
      }
      Entry e{k.Scalar(), path_of(k.Scalar()), kv.second, {}, false};
      e.where = cx_.locate(e.path, &k, where_);
      cx_.record(e.path, e.where);
      if (!seen.insert(e.key).second) {
        cx_.error(e.where, e.path, "'" + e.key + "' again", "each key once (duplicate key)");
        continue;
      }
      entries_.push_back(std::move(e));
    }
  }

  Context& cx_;
  std::string path_;
  Where where_{};
  bool active_ = false;
  bool finished_ = false;
  std::vector<Entry> entries_;
  std::vector<std::string> known_;
};

// ---------------------------------------------------------------------------------------------
// The numerics section is a table: one line per key, shared by the reader and the writer.

using NumericsMember =
    std::variant<double Numerics::*, int Numerics::*, bool Numerics::*,
                 std::optional<double> Numerics::*, config::SourceTerm Numerics::*,
                 config::DensityAt Numerics::*, config::Gradient Numerics::*,
                 config::CompressibilityRhs Numerics::*, config::Preconditioner Numerics::*,
                 config::OnTrouble Numerics::*>;

struct NumericsKey {
  const char* key;
  NumericsMember member;
};

const NumericsKey kNumericsKeys[] = {
    {"influence_radius", &Numerics::re_over_l0},
    {"neighbor_reuse_weight", &Numerics::neighbor_reuse_weight},
    {"source_term", &Numerics::source},
    {"source_gamma", &Numerics::gamma},
    {"source_density", &Numerics::density_at},
    {"compressibility", &Numerics::alpha},
    {"compressibility_rhs", &Numerics::compressibility_rhs},
    {"pressure_gradient", &Numerics::gradient},
    {"gradient_floor", &Numerics::gradient_floor},
    {"pmin_weight", &Numerics::pmin_weight},
    {"wall_row_flux", &Numerics::wall_row_flux},
    {"wall_dirichlet_above_surface", &Numerics::wall_dirichlet_above_surface},
    {"surface_beta", &Numerics::surface_beta},
    {"surface_beta_count", &Numerics::surface_beta_count},
    {"stabilising_viscosity", &Numerics::stabilising_viscosity},
    {"collision_distance", &Numerics::collision_distance},
    {"restitution", &Numerics::restitution},
    {"collision_separation", &Numerics::collision_separation},
    {"courant", &Numerics::courant},
    {"viscous_number", &Numerics::viscous_number},
    {"dt_max", &Numerics::dt_max},
    {"dt_min", &Numerics::dt_min},
    {"dt_fixed", &Numerics::dt_fixed},
    {"preconditioner", &Numerics::preconditioner},
    {"ppe_tolerance", &Numerics::ppe_tolerance},
    {"ppe_max_iterations", &Numerics::ppe_max_iterations},
    {"amg_setup_interval", &Numerics::amg_setup_interval},
    {"on_ppe_failure", &Numerics::on_ppe_failure},
    {"on_courant_violation", &Numerics::on_courant_violation},
    {"max_lost_particles", &Numerics::max_lost_particles},
    {"on_lost_particles", &Numerics::on_lost_particles},
};

// ---------------------------------------------------------------------------------------------
// Sections with rules of their own.

// Exactly one of two alternative keys (e.g. kinematic_viscosity | dynamic_viscosity). Returns
// which one is present (0, 1; -1 for none or both, reported). Neither is an error if required.
int one_of(MapReader& m, const std::string& a, const std::string& b, bool required,
           const std::string& who) {
  const bool ha = m.has(a), hb = m.has(b);
  if (ha && hb) {
    m.take(a);
    m.fail(*m.take(b), "only one of " + a + " and " + b + " (both given)");
    return -1;
  }
  if (!ha && !hb) {
    m.take(a);
    m.take(b);
    if (required && m.active()) m.missing(a, "a number (or " + b + ") for " + who);
    return -1;
  }
  return ha ? 0 : 1;
}

void read_viscosity(MapReader& m, Context& cx, Material& mat, bool density_ok, bool required) {
  const std::string nu_key = "kinematic_viscosity", mu_key = "dynamic_viscosity";
  const int which = one_of(m, nu_key, mu_key, required, "a fluid material");
  if (which == 0) m.optional(nu_key, mat.kinematic_viscosity);
  if (which != 1) return;
  double mu = 0.0;
  cx.suppress(m.path_of(nu_key));  // its value comes from dynamic_viscosity
  if (!m.optional(mu_key, mu)) return;
  if (!(mu >= 0.0)) {
    m.fail(*m.take(mu_key), "a number >= 0 (Pa s)");
  } else if (density_ok && mat.density > 0.0) {
    mat.kinematic_viscosity = mu / mat.density;
    return;
  }
}

void read_friction(MapReader& m, Context& cx, Material& mat, bool required) {
  const std::string mu_key = "friction_coefficient", deg_key = "friction_angle_deg";
  const int which = one_of(m, mu_key, deg_key, required, "a solid material");
  if (which == 0) mat.friction_given = m.optional(mu_key, mat.friction_coefficient);
  if (which != 1) return;
  double deg = 0.0;
  cx.suppress(m.path_of(mu_key));  // its value comes from friction_angle_deg
  if (!m.optional(deg_key, deg)) return;
  if (!(deg >= 0.0 && deg < 90.0)) {
    m.fail(*m.take(deg_key), "a number in [0, 90) (degrees)");
    return;
  }
  mat.friction_coefficient = std::tan(deg * std::numbers::pi / 180.0);
  mat.friction_given = true;
}

Material read_material(MapReader& m, Context& cx) {
  Material mat;
  m.required("name", mat.name);
  const bool kind_ok = m.required("kind", mat.kind);
  if (!kind_ok) {  // which keys apply is unknown: read them all, leniently
    m.optional("density", mat.density);
    read_viscosity(m, cx, mat, true, false);
    read_friction(m, cx, mat, false);
    return mat;
  }
  const std::string fluid_only = "no such key for a " + std::string(config::to_string(mat.kind)) +
                                 " material (only fluid materials take it)";
  const std::string solid_wall =
      "no such key for a fluid material (only solid and wall materials take it)";
  switch (mat.kind) {
    case Kind::Fluid: {
      const bool density_ok = m.required("density", mat.density);
      read_viscosity(m, cx, mat, density_ok, true);
      m.forbid("friction_coefficient", solid_wall);
      m.forbid("friction_angle_deg", solid_wall);
      break;
    }
    case Kind::Solid:
    case Kind::Wall:
    case Kind::Dummy:
      if (mat.kind == Kind::Solid) {
        m.required("density", mat.density);
      } else {
        m.optional("density", mat.density);
      }
      read_friction(m, cx, mat, mat.kind == Kind::Solid);
      m.forbid("kinematic_viscosity", fluid_only);
      m.forbid("dynamic_viscosity", fluid_only);
      break;
  }
  return mat;
}

// The first line that is neither blank, a comment nor a document marker ("" if none).
std::string first_content_line(const std::string& text, int& line) {
  std::istringstream in(text);
  std::string s;
  for (line = 1; std::getline(in, s); ++line) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos || s[b] == '#' || s[0] == '%' || s.rfind("---", 0) == 0 ||
        s.rfind("...", 0) == 0) {
      continue;
    }
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, std::min<std::size_t>(e - b + 1, 60));
  }
  return {};
}

Case read_document(Context& cx, const YAML::Node& root, const std::string& text,
                   const std::string& file) {
  Case c;
  c.source_file = file;
  c.name = std::filesystem::path(file).stem().string();

  int line = 0;
  const std::string content =
      root.IsDefined() && root.IsNull() ? first_content_line(text, line) : std::string();
  MapReader top = content.empty() ? MapReader(cx, root) : MapReader(cx, content, line);
  top.optional("name", c.name);
  if (top.required("dimension", c.dimension) && (c.dimension == 2 || c.dimension == 3)) {
    cx.dimension = c.dimension;  // validate() reports any other value
  }
  if (c.dimension == 3) c.gravity = {0.0, 0.0, -9.81};
  top.required("particle_spacing", c.l0, " (m)");
  top.optional("gravity", c.gravity);
  {
    MapReader d(top, "domain", Need::Required);
    d.required("min", c.domain_min);
    d.required("max", c.domain_max);
  }
  {
    MapReader t(top, "time", Need::Required);
    t.required("end", c.end_time, " (s)");
    t.required("output_interval", c.output.interval, " (s)");
    t.optional("max_steps", c.max_steps);
    t.optional("checkpoint_every", c.output.checkpoint_every);
  }
  top.each("materials", Need::Required, "materials",
           [&](MapReader& m, std::size_t) { c.materials.push_back(read_material(m, cx)); });
  {
    MapReader g(top, "geometry", Need::Required);
    g.each("tanks", Need::Optional, "tanks", [&](MapReader& m, std::size_t) {
      Tank t;
      m.required("material", t.material);
      m.required("min", t.min);
      m.required("max", t.max);
      m.optional("wall_layers", t.wall_layers);
      m.optional("dummy_layers", t.dummy_layers);
      c.tanks.push_back(t);
    });
    g.each("blocks", Need::Optional, "blocks", [&](MapReader& m, std::size_t) {
      Block b;
      m.required("material", b.material);
      m.required("min", b.min);
      m.required("max", b.max);
      m.optional("jitter", b.jitter);
      b.motion.enabled = m.has("motion");
      MapReader mo(m, "motion", Need::Optional);
      if (b.motion.enabled) {
        mo.required("velocity", b.motion.velocity);
        mo.optional("start", b.motion.start);
        mo.required("stop", b.motion.stop);
      }
      c.blocks.push_back(b);
    });
  }
  {
    MapReader n(top, "numerics", Need::Optional);
    for (const auto& k : kNumericsKeys) {
      std::visit([&](auto member) { n.optional(k.key, c.numerics.*member); }, k.member);
    }
    MapReader f(n, "friction", Need::Optional);
    auto& fr = c.numerics.friction;
    f.optional("strip", fr.strip);
    f.optional("strip_half_width", fr.strip_half_width);
    f.optional("inertia", fr.inertia);
    f.optional("stage", fr.stage);
    f.optional("iterations", fr.iterations);
    f.optional("pair_load", fr.pair_load);
    f.optional("contact_distance", fr.contact_distance);
    if (config::loads_every_contact(fr.pair_load))
      f.optional("lateral_load", fr.lateral_load);
    else
      f.forbid("lateral_load",
               "no lateral_load with pair_load upper or average (their side-by-side "
               "contacts carry no load)");
    f.optional("ordering", fr.ordering);
    f.optional("warm_start", fr.warm_start);
  }
  {
    // Present = enabled, also when left empty (`settle:` with nothing: the defaults).
    c.settle.enabled = top.has("settle");
    MapReader st(top, "settle", Need::Optional);
    st.optional("max_speed", c.settle.max_speed);
    st.optional("hold", c.settle.hold);
  }
  return c;
}

// ---------------------------------------------------------------------------------------------
// --set overrides, applied to the YAML tree before reading.

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : s) {
    if (ch == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  out.push_back(cur);
  return out;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

void apply_override(Context& cx, YAML::Node& root, const std::string& arg, int rank) {
  const Where w{rank, 0};
  const auto eq = arg.find('=');
  const std::string key = eq == std::string::npos ? std::string() : trim(arg.substr(0, eq));
  std::vector<std::string> segs = split(key, '.');
  if (key.empty() || std::any_of(segs.begin(), segs.end(), [](auto& s) { return s.empty(); })) {
    cx.error_text(w, "found '" + arg + "', expected key.path=value (e.g. numerics.courant=0.1)");
    return;
  }
  if (segs[0] == "blocks" || segs[0] == "tanks") segs.insert(segs.begin(), "geometry");

  YAML::Node value;
  try {
    value = YAML::Load(arg.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    cx.error(w, key, "'" + arg.substr(eq + 1) + "'", "a YAML value (" + e.msg + ")");
    return;
  }

  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  YAML::Node cur = root;
  std::string path;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const std::string& seg = segs[i];
    const bool last = i + 1 == segs.size();
    const std::string here = path.empty() ? "(case)" : path;
    if (cur.IsSequence()) {
      std::size_t idx = 0;
      const auto r = std::from_chars(seg.data(), seg.data() + seg.size(), idx);
      if (r.ec != std::errc() || r.ptr != seg.data() + seg.size()) {  // an item by name
        std::vector<std::string> names;
        idx = cur.size() + 1;
        for (std::size_t j = 0; j < cur.size(); ++j) {
          const YAML::Node item = cur[j];
          const YAML::Node name = item.IsMap() ? item["name"] : YAML::Node();
          if (name.IsDefined() && name.IsScalar()) {
            names.push_back(name.Scalar());
            if (name.Scalar() == seg && idx > cur.size()) idx = j;
          }
        }
        if (idx > cur.size()) {
          std::string expected = fmt::format("an index 0..{} or the name of an item of {}",
                                             cur.size() == 0 ? 0 : cur.size() - 1, here);
          if (!names.empty()) expected += " (" + join(names) + ")";
          const std::string hint = config::closest(seg, names);
          if (!hint.empty()) expected += "; did you mean '" + hint + "'?";
          cx.error(w, path + "." + seg, "'" + seg + "'", expected);
          return;
        }
      } else if (idx > cur.size()) {
        cx.error(w, path + "." + seg, "'" + seg + "'",
                 fmt::format("an index 0..{} of {} (or {} to add an item)",
                             cur.size() == 0 ? 0 : cur.size() - 1, here, cur.size()));
        return;
      }
      path += "." + std::to_string(idx);
      if (idx == cur.size()) cur.push_back(YAML::Node(YAML::NodeType::Map));
      if (last) {
        cur[idx] = value;
      } else {
        YAML::Node child = cur[idx];
        cur.reset(child);
      }
    } else if (cur.IsMap() || cur.IsNull()) {
      path = path.empty() ? seg : path + "." + seg;
      if (last) {
        cur[seg] = value;
      } else {
        YAML::Node child = cur[seg];
        if (!child.IsDefined() || child.IsNull()) child = YAML::Node(YAML::NodeType::Map);
        cur.reset(child);
      }
    } else {
      cx.error(w, here, found(cur),
               "a map or list to set '" + key + "' in (it is a single value here)");
      return;
    }
  }
  cx.add_override(path, rank);
}

// The line of a "---" that starts a second document (0 if none): a "---" at column 0 always
// starts a document; one before any content merely opens the first.
int second_document_line(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  bool content = false;
  for (int n = 1; std::getline(in, line); ++n) {
    const bool marker = line.rfind("---", 0) == 0 &&
                        (line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r');
    if (marker && content) return n;
    const auto first = line.find_first_not_of(" \t\r");
    if (marker) {
      const auto rest = line.find_first_not_of(" \t\r", 3);
      if (rest != std::string::npos && line[rest] != '#') content = true;
    } else if (first != std::string::npos && line[first] != '#' && line[0] != '%') {
      content = true;
    }
  }
  return 0;
}

// A note for a syntax error at a line indented with a tab (YAML allows only spaces there).
std::string tab_note(const std::string& text, int line) {
  std::istringstream in(text);
  std::string s;
  for (int n = 1; std::getline(in, s); ++n) {
    if (n < line) continue;
    const auto b = s.find_first_not_of(" \t");
    if (s.find('\t') < b) return " (the line is indented with a tab; YAML allows only spaces)";
    break;
  }
  return {};
}

Case parse(const std::string& text, const std::string& file,
           const std::vector<std::string>& overrides) {
  Context cx(file);
  // YAML::Load reads the first document only; YAML::LoadAll is not used because yaml-cpp 0.7
  // loops forever on some malformed input (e.g. text starting with ", 0]").
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    const int line = std::max(e.mark.line + 1, 1);
    throw CaseError(std::vector<std::string>{
        fmt::format("{}:{}: YAML syntax error: {}{}", file, line, e.msg, tab_note(text, line))});
  }
  if (const int line = second_document_line(text); line > 0) {
    cx.error_text(Where{0, line},
                  "found a second YAML document ('---'), expected one case per "
                  "file");
  }
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    apply_override(cx, root, overrides[i], static_cast<int>(i + 1));
  }

  Case c = read_document(cx, root, text, file);

  // Problems of meaning, except those that follow from a value that could not be read.
  std::vector<config::Issue> meaning = config::validate(c);
  std::erase_if(meaning, [&](const config::Issue& issue) { return cx.already_failed(issue); });
  for (const auto& issue : meaning) {
    cx.error(cx.where_of(issue.path), issue.path, "'" + issue.found + "'", issue.expected);
  }
  if (cx.has_errors()) throw CaseError(cx.messages());
  return c;
}

// ---------------------------------------------------------------------------------------------
// Writer.

std::string text(double v) {
  return fmt::format("{}", v);
}
std::string text(int v) {
  return std::to_string(v);
}
std::string text(long v) {
  return std::to_string(v);
}
std::string text(bool v) {
  return v ? "true" : "false";
}
template <class E>
requires std::is_enum_v<E> std::string text(E v) {
  return config::to_string(v);
}

std::string text(const std::string& s) {
  static const std::set<std::string> reserved = {"",     "~",    "null",  "Null",  "NULL", "true",
                                                 "True", "TRUE", "false", "False", "FALSE"};
  const bool plain =
      !reserved.contains(s) && std::isalpha(static_cast<unsigned char>(s[0])) &&
      std::all_of(s.begin(), s.end(), [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
      });
  if (plain) return s;
  std::string q = "\"";
  for (char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      q += '\\';
      q += ch;
    } else if (u < 0x20 || u == 0x7f) {
      q += fmt::format("\\x{:02x}", u);
    } else {
      q += ch;
    }
  }
  return q + "\"";
}

std::string text(const std::array<double, 3>& v, int d) {
  std::string s = "[";
  for (int k = 0; k < d; ++k) s += (k ? ", " : "") + text(v[static_cast<std::size_t>(k)]);
  return s + "]";
}

}  // namespace

config::Case parse_case_string(const std::string& yaml_text, const std::string& name_for_messages,
                               const std::vector<std::string>& overrides) {
  return parse(yaml_text, name_for_messages, overrides);
}

config::Case read_case(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    const bool exists = std::filesystem::exists(path, ec);
    throw CaseError(
        std::vector<std::string>{fmt::format("{}: cannot read the case file: {}", path,
                                             exists ? "not a regular file" : "no such file")});
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in) {
    throw CaseError(std::vector<std::string>{fmt::format("{}: cannot read the case file", path)});
  }
  return parse(ss.str(), path, overrides);
}

std::string resolved_yaml(const config::Case& c) {
  const int d = std::clamp(c.dimension, 2, 3);
  std::string s;
  auto line = [&](int indent, const std::string& key, const std::string& value) {
    s += std::string(static_cast<std::size_t>(indent), ' ') + key + ":" +
         (value.empty() ? "" : " " + value) + "\n";
  };
  s += "# Resolved case: every default filled in (docs/case-format.md).\n";
  line(0, "name", text(c.name));
  line(0, "dimension", text(c.dimension));
  line(0, "particle_spacing", text(c.l0));
  line(0, "gravity", text(c.gravity, d));
  line(0, "domain", "");
  line(2, "min", text(c.domain_min, d));
  line(2, "max", text(c.domain_max, d));
  line(0, "time", "");
  line(2, "end", text(c.end_time));
  line(2, "output_interval", text(c.output.interval));
  if (c.max_steps) line(2, "max_steps", text(*c.max_steps));
  if (c.output.checkpoint_every) line(2, "checkpoint_every", text(*c.output.checkpoint_every));
  line(0, "materials", c.materials.empty() ? "[]" : "");
  for (const auto& m : c.materials) {
    line(2, "- name", text(m.name));
    line(4, "kind", text(m.kind));
    line(4, "density", text(m.density));
    if (m.kind == Kind::Fluid) {
      line(4, "kinematic_viscosity", text(m.kinematic_viscosity));
    } else if (m.kind == Kind::Solid || m.friction_given) {
      line(4, "friction_coefficient", text(m.friction_coefficient));
    }
  }
  line(0, "geometry", "");
  line(2, "tanks", c.tanks.empty() ? "[]" : "");
  for (const auto& t : c.tanks) {
    line(4, "- material", text(t.material));
    line(6, "min", text(t.min, d));
    line(6, "max", text(t.max, d));
    line(6, "wall_layers", text(t.wall_layers));
    line(6, "dummy_layers", text(t.dummy_layers));
  }
  line(2, "blocks", c.blocks.empty() ? "[]" : "");
  for (const auto& b : c.blocks) {
    line(4, "- material", text(b.material));
    line(6, "min", text(b.min, d));
    line(6, "max", text(b.max, d));
    if (b.jitter != 0.0) line(6, "jitter", text(b.jitter));
    if (b.motion.enabled) {
      line(6, "motion", "");
      line(8, "velocity", text(b.motion.velocity, d));
      line(8, "start", text(b.motion.start));
      line(8, "stop", text(b.motion.stop));
    }
  }
  line(0, "numerics", "");
  for (const auto& k : kNumericsKeys) {
    std::visit(
        [&](auto member) {
          const auto& v = c.numerics.*member;
          if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::optional<double>>) {
            if (v) line(2, k.key, text(*v));
          } else {
            line(2, k.key, text(v));
          }
        },
        k.member);
  }
  const auto& fr = c.numerics.friction;
  line(2, "friction", "");
  line(4, "strip", text(fr.strip));
  line(4, "strip_half_width", text(fr.strip_half_width));
  line(4, "inertia", text(fr.inertia));
  line(4, "stage", text(fr.stage));
  line(4, "iterations", text(fr.iterations));
  line(4, "pair_load", text(fr.pair_load));
  line(4, "contact_distance", text(fr.contact_distance));
  if (config::loads_every_contact(fr.pair_load)) line(4, "lateral_load", text(fr.lateral_load));
  line(4, "ordering", text(fr.ordering));
  line(4, "warm_start", text(fr.warm_start));
  if (c.settle.enabled) {
    line(0, "settle", "");
    line(2, "max_speed", text(c.settle.max_speed));
    line(2, "hold", text(c.settle.hold));
  }
  return s;
}

}  // namespace talus::io
