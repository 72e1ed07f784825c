#include "talus/config/case.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace talus::config {

const char* to_string(Kind k) {
  switch (k) {
    case Kind::Fluid:
      return "fluid";
    case Kind::Solid:
      return "solid";
    case Kind::Wall:
      return "wall";
    case Kind::Dummy:
      return "dummy";
  }
  return "?";
}

const char* to_string(SourceTerm v) {
  switch (v) {
    case SourceTerm::Mixed:
      return "mixed";
    case SourceTerm::Density:
      return "density";
  }
  return "?";
}

const char* to_string(DensityAt v) {
  switch (v) {
    case DensityAt::StepStart:
      return "step-start";
    case DensityAt::Predicted:
      return "predicted";
  }
  return "?";
}

const char* to_string(Gradient v) {
  switch (v) {
    case Gradient::Standard:
      return "standard";
    case Gradient::Corrected:
      return "corrected";
  }
  return "?";
}

const char* to_string(CompressibilityRhs v) {
  switch (v) {
    case CompressibilityRhs::None:
      return "none";
    case CompressibilityRhs::PreviousPressure:
      return "previous-pressure";
  }
  return "?";
}

const char* to_string(Preconditioner v) {
  switch (v) {
    case Preconditioner::Jacobi:
      return "jacobi";
    case Preconditioner::IncompleteCholesky:
      return "incomplete-cholesky";
    case Preconditioner::ModifiedIncompleteCholesky:
      return "modified-incomplete-cholesky";
    case Preconditioner::Amg:
      return "amg";
    case Preconditioner::Auto:
      return "auto";
  }
  return "?";
}

const char* to_string(Strip v) {
  switch (v) {
    case Strip::Sharp:
      return "sharp";
    case Strip::Hat:
      return "hat";
  }
  return "?";
}

const char* to_string(FrictionStage v) {
  switch (v) {
    case FrictionStage::Predicted:
      return "predicted";
    case FrictionStage::PredictedWithoutGravity:
      return "predicted-without-gravity";
    case FrictionStage::PredictedWithPressure:
      return "predicted-with-pressure";
    case FrictionStage::Corrected:
      return "corrected";
    case FrictionStage::Projected:
      return "projected";
  }
  return "?";
}

const char* to_string(OnTrouble v) {
  switch (v) {
    case OnTrouble::Stop:
      return "stop";
    case OnTrouble::Warn:
      return "warn";
  }
  return "?";
}

const char* to_string(FrictionOrdering v) {
  switch (v) {
    case FrictionOrdering::Height:
      return "height";
    case FrictionOrdering::Index:
      return "index";
  }
  return "?";
}

const char* to_string(PairLoad v) {
  switch (v) {
    case PairLoad::Average:
      return "average";
    case PairLoad::Upper:
      return "upper";
    case PairLoad::Isotropic:
      return "isotropic";
    case PairLoad::Pressure:
      return "pressure";
  }
  return "?";
}

int material_index(const Case& c, const std::string& name) {
  for (std::size_t i = 0; i < c.materials.size(); ++i) {
    if (c.materials[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

namespace {

// Optimal string alignment distance (Levenshtein plus adjacent transpositions).
int edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

std::string num(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string vec(const std::array<double, 3>& v, int d) {
  std::string s = "[";
  for (int k = 0; k < d; ++k) {
    if (k > 0) s += ", ";
    s += num(v[static_cast<std::size_t>(k)]);
  }
  return s + "]";
}

// A computed value as a message shows it: rounded to 12 significant digits, so that
// 0.4 + 3 * 0.01 reads 0.43 and not 0.43000000000000005.
std::array<double, 3> tidy(std::array<double, 3> v) {
  for (double& x : v) {
    if (!std::isfinite(x)) continue;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", x);
    x = std::strtod(buf, nullptr);
  }
  return v;
}

std::string box(const std::array<double, 3>& lo, const std::array<double, 3>& hi, int d) {
  return "min " + vec(lo, d) + ", max " + vec(hi, d);
}

bool finite(const std::array<double, 3>& v, int d) {
  for (int k = 0; k < d; ++k) {
    if (!std::isfinite(v[static_cast<std::size_t>(k)])) return false;
  }
  return true;
}

// min < max in every used component (and all finite).
bool ordered(const std::array<double, 3>& lo, const std::array<double, 3>& hi, int d) {
  if (!finite(lo, d) || !finite(hi, d)) return false;
  for (std::size_t k = 0; k < static_cast<std::size_t>(d); ++k) {
    if (!(lo[k] < hi[k])) return false;
  }
  return true;
}

bool inside(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
            const std::array<double, 3>& dlo, const std::array<double, 3>& dhi, int d, double tol) {
  for (std::size_t k = 0; k < static_cast<std::size_t>(d); ++k) {
    if (lo[k] < dlo[k] - tol || hi[k] > dhi[k] + tol) return false;
  }
  return true;
}

bool overlap(const Block& a, const Block& b, int d, double tol) {
  for (std::size_t k = 0; k < static_cast<std::size_t>(d); ++k) {
    if (std::min(a.max[k], b.max[k]) - std::max(a.min[k], b.min[k]) <= tol) return false;
  }
  return true;
}

std::string material_names(const Case& c) {
  std::string s;
  for (const auto& m : c.materials) {
    if (!s.empty()) s += ", ";
    s += m.name;
  }
  return s;
}

std::vector<std::string> names_of(const Case& c) {
  std::vector<std::string> v;
  for (const auto& m : c.materials) v.push_back(m.name);
  return v;
}

// The axis gravity points along (largest |g| component; the last axis when g = 0) and whether
// "up" is the max side of that axis. The open top of a tank is the face on the up side.
std::pair<std::size_t, bool> up_axis(const Case& c) {
  std::size_t axis = static_cast<std::size_t>(c.dimension - 1);
  double best = 0.0;
  for (std::size_t k = 0; k < static_cast<std::size_t>(c.dimension); ++k) {
    if (std::abs(c.gravity[k]) > best) {
      best = std::abs(c.gravity[k]);
      axis = k;
    }
  }
  return {axis, !(c.gravity[axis] > 0.0)};
}

class Checks {
 public:
  explicit Checks(std::vector<Issue>& out) : out_(out) {}
  void add(std::string path, std::string found, std::string expected,
           std::vector<std::string> inputs = {}) {
    out_.push_back({std::move(path), std::move(found), std::move(expected), std::move(inputs)});
  }
  // Scalar range checks; `ok` is evaluated by the caller so NaN always fails.
  void need(bool ok, const std::string& path, double value, const std::string& expected,
            std::vector<std::string> inputs = {}) {
    if (!ok || !std::isfinite(value)) add(path, num(value), expected, std::move(inputs));
  }

 private:
  std::vector<Issue>& out_;
};

void check_numerics(const Numerics& n, Checks& ck) {
  const std::string p = "numerics.";
  ck.need(n.re_over_l0 > 1.0, p + "influence_radius", n.re_over_l0, "a number > 1 (re/l0)");
  ck.need(n.neighbor_reuse_weight >= 0.0 && n.neighbor_reuse_weight <= 1e-2,
          p + "neighbor_reuse_weight", n.neighbor_reuse_weight, "a number in [0, 0.01]");
  ck.need(n.gamma >= 0.0, p + "source_gamma", n.gamma, "a number >= 0");
  ck.need(n.alpha >= 0.0, p + "compressibility", n.alpha, "a number >= 0 (1/Pa)");
  ck.need(n.gradient_floor >= 0.0 && n.gradient_floor <= 1.0, p + "gradient_floor",
          n.gradient_floor, "a number in [0, 1] (fraction of the full-lattice eigenvalue 1/d)");
  ck.need(n.pmin_weight >= 0.0 && n.pmin_weight <= 1.0, p + "pmin_weight", n.pmin_weight,
          "a number in [0, 1]");
  ck.need(n.surface_beta > 0.0 && n.surface_beta <= 1.5, p + "surface_beta", n.surface_beta,
          "a number in (0, 1.5]");
  ck.need(n.surface_beta_count > 0.0 && n.surface_beta_count <= 1.5, p + "surface_beta_count",
          n.surface_beta_count, "a number in (0, 1.5]");
  ck.need(n.stabilising_viscosity >= 0.0, p + "stabilising_viscosity", n.stabilising_viscosity,
          "a number >= 0 (m^2/s)");
  ck.need(n.collision_distance > 0.0 && n.collision_distance < 1.0, p + "collision_distance",
          n.collision_distance, "a number in (0, 1)");
  ck.need(n.restitution >= 0.0 && n.restitution <= 1.0, p + "restitution", n.restitution,
          "a number in [0, 1]");
  ck.need(n.collision_separation >= 0.0 && n.collision_separation <= 1.0,
          p + "collision_separation", n.collision_separation, "a number in [0, 1]");
  ck.need(n.courant > 0.0 && n.courant <= 1.0, p + "courant", n.courant, "a number in (0, 1]");
  ck.need(n.viscous_number > 0.0 && n.viscous_number <= 0.5, p + "viscous_number", n.viscous_number,
          "a number in (0, 0.5]");
  const bool dt_max_ok = n.dt_max > 0.0 && std::isfinite(n.dt_max);
  ck.need(dt_max_ok, p + "dt_max", n.dt_max, "a number > 0 (s)");
  if (!(n.dt_min > 0.0)) {
    ck.need(false, p + "dt_min", n.dt_min, "a number > 0 (s)");
  } else if (dt_max_ok) {
    ck.need(n.dt_min < n.dt_max, p + "dt_min", n.dt_min,
            "a number < numerics.dt_max (" + num(n.dt_max) + " s)", {p + "dt_max"});
  }
  if (n.dt_fixed) {
    const double f = *n.dt_fixed;
    if (!(f > 0.0)) {
      ck.need(false, p + "dt_fixed", f, "a number > 0 (s)");
    } else if (n.dt_min > 0.0) {
      ck.need(f >= n.dt_min, p + "dt_fixed", f,
              "a number >= numerics.dt_min (" + num(n.dt_min) + " s)", {p + "dt_min"});
    }
  }
  ck.need(n.ppe_tolerance > 0.0 && n.ppe_tolerance < 1.0, p + "ppe_tolerance", n.ppe_tolerance,
          "a number in (0, 1)");
  if (n.amg_setup_interval < 1) {
    ck.add(p + "amg_setup_interval", std::to_string(n.amg_setup_interval), "an integer >= 1");
  }
  if (n.ppe_max_iterations < 1) {
    ck.add(p + "ppe_max_iterations", std::to_string(n.ppe_max_iterations), "an integer >= 1");
  }
  if (n.max_lost_particles < 0) {
    ck.add(p + "max_lost_particles", std::to_string(n.max_lost_particles), "an integer >= 0");
  }
  const Friction& f = n.friction;
  ck.need(f.strip_half_width > 0.0 && f.strip_half_width <= 2.0, p + "friction.strip_half_width",
          f.strip_half_width, "a number in (0, 2] (times l0)");
  if (n.re_over_l0 > 1.0)  // (an invalid influence radius has its own message)
    ck.need(f.contact_distance > 0.0 && f.contact_distance <= n.re_over_l0,
            p + "friction.contact_distance", f.contact_distance,
            "a number in (0, re/l0] (times l0)");
  ck.need(f.lateral_load >= 0.0 && f.lateral_load <= 1.0, p + "friction.lateral_load",
          f.lateral_load, "a number in [0, 1]");
  if (f.iterations < 1 || f.iterations > 1000) {
    ck.add(p + "friction.iterations", std::to_string(f.iterations), "an integer in [1, 1000]");
  }
}

void check_settle(const Case& c, bool end_ok, Checks& ck) {
  if (!c.settle.enabled) return;  // the defaults of an absent section are never used
  const Settle& s = c.settle;
  ck.need(s.max_speed > 0.0, "settle.max_speed", s.max_speed, "a number > 0 (m/s)");
  if (!(s.hold > 0.0)) {
    ck.need(false, "settle.hold", s.hold, "a number > 0 (s)");
  } else if (end_ok) {
    ck.need(s.hold <= c.end_time, "settle.hold", s.hold,
            "a number <= time.end (" + num(c.end_time) + " s)", {"time.end"});
  }
}

void check_materials(const Case& c, Checks& ck) {
  if (c.materials.empty()) ck.add("materials", "[]", "a list of at least one material");
  for (std::size_t i = 0; i < c.materials.size(); ++i) {
    const Material& m = c.materials[i];
    const std::string p = "materials." + std::to_string(i) + ".";
    if (m.name.empty()) {
      ck.add(p + "name", "", "a non-empty name");
    } else {
      for (std::size_t j = 0; j < i; ++j) {
        if (c.materials[j].name == m.name) {
          ck.add(
              p + "name", m.name,
              "a name not already used (materials." + std::to_string(j) + " is '" + m.name + "')",
              {"materials." + std::to_string(j) + ".name"});
          break;
        }
      }
    }
    if (m.kind != Kind::Fluid && m.kind != Kind::Solid && m.kind != Kind::Wall) {
      ck.add(p + "kind", to_string(m.kind), "one of fluid, solid, wall");
    }
    ck.need(m.density > 0.0, p + "density", m.density, "a number > 0 (kg/m^3)");
    ck.need(m.kinematic_viscosity >= 0.0, p + "kinematic_viscosity", m.kinematic_viscosity,
            "a number >= 0 (m^2/s)");
    ck.need(m.friction_coefficient >= 0.0, p + "friction_coefficient", m.friction_coefficient,
            "a number >= 0");
  }
}

// Name lookup shared by blocks and tanks; returns the material or nullptr (issue recorded).
const Material* check_material_ref(const Case& c, const std::string& path, const std::string& name,
                                   bool want_wall, Checks& ck) {
  const int mi = material_index(c, name);
  if (mi < 0) {
    std::string expected = "the name of a material (" + material_names(c) + ")";
    const std::string hint = closest(name, names_of(c));
    if (!hint.empty()) expected += "; did you mean '" + hint + "'?";
    ck.add(path, name, expected, {"materials"});
    return nullptr;
  }
  const Material& m = c.materials[static_cast<std::size_t>(mi)];
  const bool moving = m.kind == Kind::Fluid || m.kind == Kind::Solid;
  if (want_wall && m.kind != Kind::Wall) {
    ck.add(path, name,
           std::string("a wall material ('") + name + "' is a " + to_string(m.kind) + " material)",
           {"materials." + std::to_string(mi) + ".kind"});
  } else if (!want_wall && !moving) {
    ck.add(path, name,
           std::string("a fluid or solid material ('") + name + "' is a " + to_string(m.kind) +
               " material)",
           {"materials." + std::to_string(mi) + ".kind"});
  }
  return &m;
}

void check_geometry(const Case& c, bool dim_ok, bool domain_ok, Checks& ck) {
  const int d = c.dimension;
  const double tol = c.l0 > 0.0 && std::isfinite(c.l0) ? 1e-9 * c.l0 : 0.0;
  const std::vector<std::string> domain_inputs = {"domain.min", "domain.max", "dimension",
                                                  "particle_spacing"};

  if (c.blocks.empty()) ck.add("geometry.blocks", "[]", "a list of at least one block");
  std::vector<bool> block_ok(c.blocks.size(), false);
  for (std::size_t i = 0; i < c.blocks.size(); ++i) {
    const Block& b = c.blocks[i];
    const std::string p = "geometry.blocks." + std::to_string(i);
    // A block with a motion is a gate of wall particles; any other block is fluid or solid.
    check_material_ref(c, p + ".material", b.material, b.motion.enabled, ck);
    ck.need(b.jitter >= 0.0 && b.jitter <= 0.25, p + ".jitter", b.jitter,
            "a number in [0, 0.25] (l0)");
    ck.need(!b.motion.enabled || b.jitter == 0.0, p + ".jitter", b.jitter,
            "0 on a block with a motion (a gate is a rigid lattice of wall particles)",
            {p + ".motion"});
    if (b.motion.enabled) {
      const std::string q = p + ".motion";
      ck.need(b.motion.start >= 0.0, q + ".start", b.motion.start, "a number >= 0 (s)");
      ck.need(b.motion.stop > b.motion.start, q + ".stop", b.motion.stop,
              "a time after motion.start (s)", {q + ".start"});
    }
    if (!dim_ok) continue;
    if (!ordered(b.min, b.max, d)) {
      ck.add(p + ".max", vec(b.max, d), "every component greater than min " + vec(b.min, d),
             {p + ".min", "dimension"});
      continue;
    }
    block_ok[i] = true;
    std::vector<std::string> inputs = domain_inputs;
    inputs.insert(inputs.end(), {p + ".min", p + ".max"});
    if (domain_ok && !inside(b.min, b.max, c.domain_min, c.domain_max, d, tol)) {
      ck.add(p, box(b.min, b.max, d),
             "a block inside the domain (" + box(c.domain_min, c.domain_max, d) + ")", inputs);
    } else if (domain_ok && b.motion.enabled && b.motion.stop > b.motion.start) {
      // Where the gate ends up: it must stay inside the domain.
      std::array<double, 3> lo = b.min, hi = b.max;
      const double span = b.motion.stop - b.motion.start;
      for (int k = 0; k < d; ++k) {
        lo[static_cast<size_t>(k)] += span * b.motion.velocity[static_cast<size_t>(k)];
        hi[static_cast<size_t>(k)] += span * b.motion.velocity[static_cast<size_t>(k)];
      }
      if (!inside(lo, hi, c.domain_min, c.domain_max, d, tol)) {
        inputs.insert(inputs.end(),
                      {p + ".motion.velocity", p + ".motion.start", p + ".motion.stop"});
        ck.add(p + ".motion", "a gate ending at " + box(lo, hi, d),
               "a motion that keeps the block inside the domain (" +
                   box(c.domain_min, c.domain_max, d) + ")",
               inputs);
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (block_ok[j] && overlap(b, c.blocks[j], d, tol)) {
        const std::string q = "geometry.blocks." + std::to_string(j);
        ck.add(p, box(b.min, b.max, d),
               "no overlap with " + q + " (" + box(c.blocks[j].min, c.blocks[j].max, d) + ")",
               {p + ".min", p + ".max", q + ".min", q + ".max", "dimension", "particle_spacing"});
      }
    }
  }

  const double re = c.numerics.re_over_l0;
  for (std::size_t i = 0; i < c.tanks.size(); ++i) {
    const Tank& t = c.tanks[i];
    const std::string p = "geometry.tanks." + std::to_string(i);
    check_material_ref(c, p + ".material", t.material, true, ck);
    bool layers_ok = true;
    if (t.wall_layers < 1) {
      ck.add(p + ".wall_layers", std::to_string(t.wall_layers), "an integer >= 1");
      layers_ok = false;
    }
    if (t.dummy_layers < 0) {
      ck.add(p + ".dummy_layers", std::to_string(t.dummy_layers), "an integer >= 0");
      layers_ok = false;
    }
    // In long long and double: the sum of two large ints, or a huge re, must not overflow.
    const long long layers = static_cast<long long>(t.wall_layers) + t.dummy_layers;
    if (layers_ok && std::isfinite(re) && re > 1.0 && static_cast<double>(layers) < re - 1e-9) {
      const double needed = std::ceil(re - 1e-9);
      ck.add(p + ".dummy_layers",
             "wall_layers " + std::to_string(t.wall_layers) + " + dummy_layers " +
                 std::to_string(t.dummy_layers) + " = " + std::to_string(layers),
             "at least " + num(needed) +
                 " layers in all (the wall must be as thick as numerics.influence_radius " +
                 num(re) + " l0)",
             {p + ".wall_layers", "numerics.influence_radius"});
    }
    if (!dim_ok) continue;
    if (!ordered(t.min, t.max, d)) {
      ck.add(p + ".max", vec(t.max, d), "every component greater than min " + vec(t.min, d),
             {p + ".min", "dimension"});
      continue;
    }
    if (!domain_ok || !layers_ok || !(c.l0 > 0.0) || !std::isfinite(c.l0)) continue;
    // The outer boundary: the inner box grown by all layers, except on the open top.
    const double grow = static_cast<double>(layers) * c.l0;
    const auto [up, up_is_max] = up_axis(c);
    std::array<double, 3> lo = t.min, hi = t.max;
    for (std::size_t k = 0; k < static_cast<std::size_t>(d); ++k) {
      if (k != up || up_is_max) lo[k] -= grow;
      if (k != up || !up_is_max) hi[k] += grow;
    }
    if (!inside(lo, hi, c.domain_min, c.domain_max, d, tol)) {
      std::vector<std::string> inputs = domain_inputs;
      inputs.insert(inputs.end(),
                    {p + ".min", p + ".max", p + ".wall_layers", p + ".dummy_layers", "gravity"});
      ck.add(p, "outer boundary " + box(tidy(lo), tidy(hi), d),
             "a tank whose walls (" + std::to_string(layers) +
                 " layers of particle_spacing outside min and max, the open top excepted) are "
                 "inside the domain (" +
                 box(c.domain_min, c.domain_max, d) + ")",
             inputs);
    }
  }
}

}  // namespace

std::string closest(const std::string& word, const std::vector<std::string>& candidates,
                    int max_distance) {
  std::string best;
  int best_d = max_distance + 1;
  for (const auto& cand : candidates) {
    const int dist = edit_distance(word, cand);
    // A short word may differ by about half its letters at most ("a" is not a typo of "name").
    const int allowed = std::max(1, static_cast<int>(word.size()) / 2);
    if (dist < best_d && dist <= allowed) {
      best = cand;
      best_d = dist;
    }
  }
  return best;
}

std::vector<Issue> validate(const Case& c) {
  std::vector<Issue> out;
  Checks ck(out);

  const bool dim_ok = c.dimension == 2 || c.dimension == 3;
  if (!dim_ok) ck.add("dimension", std::to_string(c.dimension), "2 or 3");
  ck.need(c.l0 > 0.0, "particle_spacing", c.l0, "a number > 0 (m)");

  bool domain_ok = false;
  if (dim_ok) {
    if (!finite(c.gravity, c.dimension)) {
      ck.add("gravity", vec(c.gravity, c.dimension), "finite numbers (m/s^2)", {"dimension"});
    }
    domain_ok = ordered(c.domain_min, c.domain_max, c.dimension);
    if (!domain_ok) {
      ck.add("domain.max", vec(c.domain_max, c.dimension),
             "every component greater than domain.min " + vec(c.domain_min, c.dimension),
             {"domain.min", "dimension"});
    }
  }

  const bool end_ok = c.end_time > 0.0 && std::isfinite(c.end_time);
  ck.need(end_ok, "time.end", c.end_time, "a number > 0 (s)");
  if (!(c.output.interval > 0.0)) {
    ck.need(false, "time.output_interval", c.output.interval, "a number > 0 (s)");
  } else if (end_ok) {
    ck.need(c.output.interval <= c.end_time, "time.output_interval", c.output.interval,
            "a number <= time.end (" + num(c.end_time) + " s)", {"time.end"});
  }
  if (c.max_steps && *c.max_steps < 1) {
    ck.add("time.max_steps", std::to_string(*c.max_steps), "an integer >= 1");
  }
  if (c.output.checkpoint_every && *c.output.checkpoint_every < 1) {
    ck.add("time.checkpoint_every", std::to_string(*c.output.checkpoint_every),
           "an integer >= 1 (steps)");
  }

  check_materials(c, ck);
  check_geometry(c, dim_ok, domain_ok, ck);
  check_numerics(c.numerics, ck);
  check_settle(c, end_ok, ck);
  return out;
}

}  // namespace talus::config
