#pragma once
// Plain, validated description of a case. No YAML types here: the reader in io/ fills these
// structs and checks them; the solver only ever sees these. Units are SI and stated per field.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace talus::config {

enum class Kind : std::uint8_t { Fluid = 0, Solid = 1, Wall = 2, Dummy = 3 };

struct Material {
  std::string name;
  Kind kind = Kind::Fluid;            // fluid | solid | wall (dummy layers take the wall's)
  double density = 1000.0;            // kg/m^3
  double kinematic_viscosity = 0.0;   // m^2/s, fluids only
  double friction_coefficient = 0.0;  // -, solids (and walls: wall friction)
  bool friction_given = false;        // walls: false = use the solid's coefficient

  bool operator==(const Material&) const = default;
};

// Axis-aligned block of one moving material, filled on the lattice of spacing l0 with particle
// centres at min + (i + 1/2) l0 (so the block's faces are at min and max); or, with a motion, a
// gate of wall particles.
// Prescribed motion of a wall block (a gate): it moves with `velocity` during the steps that
// start in [start, stop), and is at rest otherwise.
struct Motion {
  bool enabled = false;
  std::array<double, 3> velocity{};  // m/s
  double start = 0.0;                // s
  double stop = 0.0;                 // s
  bool operator==(const Motion&) const = default;
};

struct Block {
  std::string material;
  std::array<double, 3> min{};  // m (z ignored in 2D)
  std::array<double, 3> max{};  // m
  Motion motion;                // wall blocks only
  double jitter = 0.0;          // l0: random offset of each particle, fluid/solid blocks only

  bool operator==(const Block&) const = default;
};

// Rectangular tank: inner faces at min and max, open top (the face against gravity), with
// wall_layers of wall particles and dummy_layers of dummy particles outside the inner faces.
struct Tank {
  std::string material;
  std::array<double, 3> min{};  // m, inner floor corner
  std::array<double, 3> max{};  // m, inner top corner (the top is open)
  int wall_layers = 1;
  int dummy_layers = 2;

  bool operator==(const Tank&) const = default;
};

enum class SourceTerm { Mixed, Density };                  // PPE source (method 6.2)
enum class DensityAt { StepStart, Predicted };             // which n enters the mixed source
enum class Gradient { Standard, Corrected };               // pressure gradient (method 4, 10.1)
enum class CompressibilityRhs { None, PreviousPressure };  // alpha P^n term on the RHS
// Auto: IncompleteCholesky below auto_amg_rows(D, solids) pressure rows (non-dummy particles), Amg
// at or above: 2 000 in 2D without solid particles (the paper's fluid cases have 2 242), 5 000
// with them and in 3D. With the hierarchy kept between steps (numerics.amg_setup_interval,
// session 9) multigrid is the faster for fluids at every size measured (docs/method-choices.md):
// from 5 624 rows in 3D (cases/dam-break-3d at 10 mm) and 2 242 in 2D (paper/fluid2, 1.22 x the
// whole step, session 16). Not for the paper's solid collapse at 2 242 rows: its steps are up to
// 1 ms, the kept levels age faster, and the PPE took 2.0 against IC(0)'s 1.66 ms a step (session
// 16). The 2D threshold stood at 5 000 until session 16, because two verification tests failed
// with multigrid; both measured one sample of a chaotic outcome, and were remade to measure the
// outcome's own scatter (docs/validation.md).
enum class Preconditioner { Jacobi, IncompleteCholesky, ModifiedIncompleteCholesky, Amg, Auto };
constexpr long auto_amg_rows(int dimension, bool solids = false) {
  return dimension == 2 && !solids ? 2000 : 5000;
}
// The preconditioner p stands for with `rows` pressure rows in `dimension` D, `solids` if any of
// them is a solid particle (p itself unless Auto).
constexpr Preconditioner resolve_preconditioner(Preconditioner p, long rows, int dimension,
                                                bool solids = false) {
  if (p != Preconditioner::Auto) return p;
  return rows >= auto_amg_rows(dimension, solids) ? Preconditioner::Amg
                                                  : Preconditioner::IncompleteCholesky;
}
enum class OnTrouble { Stop, Warn };  // what a run does when a limit is passed

// Friction of solid particles (method.md 7; docs/solid-model.md has the measured effect of each).
enum class Strip { Sharp, Hat };  // overburden strip: |dx| < a l0, or a hat of half-width l0
// Which velocity the friction sees: u*; u* less this step's gravity increment; u* plus the last
// step's pressure acceleration (the normal support the pressure is about to give); or u^{n+1}.
// Projected: as corrected, then the pressure solved again for u* plus the friction, so that
// u^{n+1} keeps the divergence the pressure asks for (the friction's share of it projected out).
enum class FrictionStage {
  Predicted,
  PredictedWithoutGravity,
  PredictedWithPressure,
  Corrected,
  Projected
};
// Normal load of a pair from the overburden: the paper's average of the two particles' p_h
// (eq. 8), or the load the pair's upper particle carries (its p_h plus its own weight).
enum class PairLoad { Average, Upper, Isotropic, Pressure };
// The loads that put a stress on every contact, side by side ones too (and so take
// Friction::lateral_load); upper and average load only the inclined contacts.
constexpr bool loads_every_contact(PairLoad p) {
  return p == PairLoad::Isotropic || p == PairLoad::Pressure;
}
// Order of the Gauss-Seidel friction sweeps: pairs by height, alternately up and down; or as
// the neighbour list gives them (particle index order), always forward.
enum class FrictionOrdering { Height, Index };

struct Friction {
  Strip strip = Strip::Hat;
  double strip_half_width = 0.65;  // -, a (times l0) of the sharp strip (paper: 0.65)
  bool inertia = true;             // include the relative-inertia load of eq. 6
  FrictionStage stage = FrictionStage::Corrected;  // which velocity the friction acts on
  int iterations = 20;                             // projected Gauss-Seidel sweeps per step
  PairLoad pair_load = PairLoad::Isotropic;
  double contact_distance = 1.5;  // -, times l0: pairs closer than this carry weight (contacts)
  // -, K of pair_load isotropic and pressure: a contact at theta to the horizontal carries the
  // stress times sin^2(theta) + K cos^2(theta) (1: every contact the same; 0: no lateral
  // stress). Not used (and not accepted in a case) with upper and average. 0.7: the gate's heaps
  // at 5 mm are all within 20 % of mu with it (docs/solid-model.md, session 23).
  double lateral_load = 0.7;
  FrictionOrdering ordering = FrictionOrdering::Height;  // sweep order of the pairs
  bool warm_start = true;  // start each step's sweeps from the last step's pair forces
  bool operator==(const Friction&) const = default;
};

// Stop the run once the deposit is at rest: the largest solid speed below max_speed for hold s.
struct Settle {
  bool enabled = false;
  double max_speed = 1.0e-3;  // m/s
  double hold = 0.5;          // s
  bool operator==(const Settle&) const = default;
};

struct Numerics {
  double re_over_l0 = 2.1;  // -, influence radius of every operator
  // -: the step-start neighbour list is the last step's (at x*, its distances taken again) while
  // the largest weight a pair missing from it could have stays below this; 0: a new search
  // every time (docs/performance-notes.md, session 21).
  double neighbor_reuse_weight = 1.0e-6;
  SourceTerm source = SourceTerm::Mixed;
  double gamma = 0.01;  // -, relaxation of the density term in the mixed source
  DensityAt density_at = DensityAt::StepStart;
  double alpha = 1.0e-9;  // 1/Pa, quasi-compressibility
  CompressibilityRhs compressibility_rhs = CompressibilityRhs::PreviousPressure;
  Gradient gradient = Gradient::Corrected;
  double gradient_floor = 0.1;  // -, least eigenvalue of the corrective matrix, in units of 1/d
  double pmin_weight = 0.25;    // -, P_ref = P_i - w (P_i - Pmin_i); 1 = plain Pmin
  bool wall_row_flux = true;    // fluid-wall divergence flux counted on the wall row
  bool wall_dirichlet_above_surface = true;  // wall at/above an adjacent surface particle: P=0
  double surface_beta = 0.97;                // -, n* < beta n0 ...
  double surface_beta_count = 0.85;          // -, ... and N < beta_N N0
  double stabilising_viscosity = 0.0;        // m^2/s, numerical viscosity added to every moving
                                             // particle (0 = off; method 10.1)
  double collision_distance = 0.5;           // -, alpha_c: pairs closer than alpha_c l0 collide
  double restitution = 0.2;                  // -, collision restitution coefficient
  double collision_separation = 0.0;  // -, share of a colliding pair's overlap undone per step
  double courant = 0.2;               // -, dt <= C l0 / max|u|
  double viscous_number = 0.125;      // -, dt <= k l0^2 / nu
  double dt_max = 1.0e-3;             // s
  double dt_min = 1.0e-7;             // s, below this the run stops
  std::optional<double> dt_fixed;     // s, fixed step (benchmarks); Courant still checked
  // IC(0): 31 it/step on fluid2 (Jacobi 118). amg needs 10, and 10-15 up to 480k particles; per
  // step IC(0) is 5 % faster at the paper size (2 242 rows) and amg 13 % faster at 4 328 rows,
  // 1.55 x at 8 082, 2.5 x at 24 000 (method-choices.md): auto picks by the row count.
  Preconditioner preconditioner = Preconditioner::Auto;
  double ppe_tolerance = 1.0e-8;  // -, relative residual |r|/|b|
  // steps: a new multigrid hierarchy at least every this many steps; between, the coarse levels
  // are kept (1: a new one every step). Also rebuilt after a step that took more than
  // pressure::kReuseGrowth times the iterations of the step that built it (docs/method-choices.md).
  int amg_setup_interval = 10;
  int ppe_max_iterations = 2000;
  OnTrouble on_ppe_failure = OnTrouble::Stop;        // not converged at the cap: stop or warn
  OnTrouble on_courant_violation = OnTrouble::Stop;  // dt_fixed above Courant 1, 10 steps
  int max_lost_particles = 0;                        // moving particles that may leave the domain
  OnTrouble on_lost_particles = OnTrouble::Stop;     // beyond that: stop (exit 4) or warn
  Friction friction;

  bool operator==(const Numerics&) const = default;
};

struct Output {
  double interval = 0.05;                // s of simulated time between VTU frames
  std::optional<long> checkpoint_every;  // steps between checkpoints (none: no checkpoints)

  bool operator==(const Output&) const = default;
};

struct Case {
  std::string name;
  std::string source_file;  // path of the case file read
  int dimension = 2;
  double l0 = 0.005;                               // m, particle spacing
  std::array<double, 3> gravity{0.0, -9.81, 0.0};  // m/s^2
  std::array<double, 3> domain_min{};              // m, particles leaving the domain are removed
  std::array<double, 3> domain_max{};              // m
  double end_time = 1.0;                           // s
  std::vector<Material> materials;
  std::vector<Block> blocks;
  std::vector<Tank> tanks;
  Numerics numerics;
  Output output;
  std::optional<long> max_steps;  // stop after this many steps (tests, previews)
  Settle settle;

  bool operator==(const Case&) const = default;
};

const char* to_string(Kind k);
const char* to_string(SourceTerm v);
const char* to_string(DensityAt v);
const char* to_string(Gradient v);
const char* to_string(CompressibilityRhs v);
const char* to_string(Preconditioner v);
const char* to_string(Strip v);
const char* to_string(FrictionStage v);
const char* to_string(PairLoad v);
const char* to_string(FrictionOrdering v);
const char* to_string(OnTrouble v);

int material_index(const Case& c, const std::string& name);  // -1 when absent

// One problem of meaning in a Case, found by validate(). `path` is the key in the case-file
// schema (docs/case-format.md), e.g. "numerics.courant" or "geometry.blocks.1"; the message reads
// "path: found 'found', expected expected". `inputs` are the other keys the check depends on (a
// reader that could not read one of them drops the issue as a consequence of that error).
struct Issue {
  std::string path;
  std::string found;
  std::string expected;
  std::vector<std::string> inputs;
};

// Every problem of meaning in c (ranges, names, kinds, geometry), all at once; empty = valid.
std::vector<Issue> validate(const Case& c);

// The candidate closest to word by edit distance (insert, delete, substitute, swap adjacent),
// when that distance is <= max_distance and <= max(1, word.size() / 2); "" otherwise (the
// first of equally close candidates wins). For "did you mean" hints.
std::string closest(const std::string& word, const std::vector<std::string>& candidates,
                    int max_distance = 3);

}  // namespace talus::config
