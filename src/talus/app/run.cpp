#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>

#include "talus/analysis/measures.hpp"
#include "talus/app/commands.hpp"
#include "talus/core/error.hpp"
#include "talus/core/memory.hpp"
#include "talus/core/parallel.hpp"
#include "talus/core/revision.hpp"
#include "talus/io/atomic_file.hpp"
#include "talus/io/case_reader.hpp"
#include "talus/io/checkpoint.hpp"
#include "talus/io/csv_series.hpp"
#include "talus/io/json.hpp"
#include "talus/io/pvd_writer.hpp"
#include "talus/io/vtu_writer.hpp"
#include "talus/solver/simulation.hpp"

namespace fs = std::filesystem;

namespace talus::app {

namespace {

using Clock = std::chrono::steady_clock;

// Set by SIGINT / SIGTERM; the step loop checks it after every step. (A signal handler can only
// reach a global: this is the one in the program.)
std::atomic<int> g_stop_signal{0};
extern "C" void on_stop_signal(int sig) {
  g_stop_signal.store(sig);
}

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = std::lround(s);
  return t >= 3600 ? fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60)
                   : fmt::format("{:02}:{:02}", t / 60, t % 60);
}

// Lowest x of the moving blocks: the back wall the dam-break measures refer to.
double back_wall_x(const config::Case& c) {
  double x = 1e300;
  for (const auto& b : c.blocks) x = std::min(x, b.min[0]);
  return x;
}

template <int D>
int run_dim(const config::Case& c, const RunOptions& opt) {
  Simulation<D> sim(c);
  const auto& der = sim.derived();
  const std::string dir = opt.out_dir;
  const bool tty = !opt.quiet && isatty(STDERR_FILENO);

  if (!opt.quiet) {
    fmt::print("talus {}: case '{}' ({}D), {} particles: {} fluid, {} solid, {} wall, {} dummy\n",
               TALUS_VERSION, c.name, D, sim.particles().size(), der.count_by_kind[0],
               der.count_by_kind[1], der.count_by_kind[2], der.count_by_kind[3]);
    fmt::print(
        "  l0 = {} m, re = {} m, n0 = {:.6f}, lambda = {:.6e} m^2, N0 = {}, first dt = {:.3e} s,"
        " threads = {}\n  output: {}\n",
        c.l0, der.re, der.ref.n0, der.ref.lambda, der.ref.count, der.first_dt, par::max_threads(),
        dir);
  }

  // Restart: the newest valid checkpoint; the series are cut back to its time.
  std::optional<SimState<D>> restored;
  std::string last_checkpoint;  // the newest one, read or written
  if (opt.restart) {
    std::vector<std::string> skipped;
    std::string& path = last_checkpoint;
    restored = io::read_latest_checkpoint<D>(dir, &skipped, &path);
    for (const auto& m : skipped) fmt::print(stderr, "talus: warning: skipped {}\n", m);
    if (!restored)
      throw IoError(fmt::format("--restart: no valid checkpoint in '{}/checkpoints'", dir));
    sim.restore(*restored);
    if (!opt.quiet)
      fmt::print("  restarted from {} (step {}, t = {} s)\n", path, sim.steps(), sim.time());
  }

  io::write_file_atomic(dir + "/case.resolved.yaml", io::resolved_yaml(c));
  io::write_file_atomic(dir + "/case.yaml", io::read_file(c.source_file));  // (may be itself)
  io::PvdWriter pvd(dir);
  if (restored) {
    pvd.load_existing();
    pvd.truncate_after(sim.time());
  }
  io::CsvSeries series(dir + "/series.csv",
                       {"time_s", "dt_s", "steps", "ppe_iterations", "ppe_residual",
                        "max_speed_m_s", "kinetic_energy_J", "front_x_m", "height_left_m",
                        "max_solid_speed_m_s", "friction_residual_m_s"},
                       restored.has_value());
  if (restored) series.truncate_after(sim.time());
  const double x_wall = back_wall_x(c);
  int frame = 0;
  long ppe_iters_since = 0, steps_since = 0;
  auto write_output = [&]() {
    const auto name = fmt::format("particles_{:06}.vtu", frame++);
    io::write_vtu<D>(dir + "/" + name, sim.particles(), sim.time());
    pvd.add(sim.time(), name);
    const auto& ps = sim.particles();
    const auto& last = sim.last();
    series.row({sim.time(), last.dt, static_cast<double>(sim.steps()),
                steps_since > 0 ? static_cast<double>(ppe_iters_since) / steps_since : 0.0,
                last.ppe_residual, last.max_speed,
                analysis::kinetic_energy(ps, sim.density(), c.l0), analysis::front_x(ps, c.l0),
                analysis::height_at(ps, x_wall, c.l0), last.max_solid_speed,
                last.friction_residual});
    ppe_iters_since = steps_since = 0;
  };

  const auto wall0 = Clock::now();
  const double end = c.end_time;
  const double interval = c.output.interval;
  long next_frame = 1;
  auto last_print = Clock::now();
  long total_iters = 0;
  int exit_code = Ok;
  std::string failure;
  double quiet_since = -1.0;  // settle: time since which the solids have been below the threshold
  bool settled = false;
  // Trouble the case asked to be warned about (numerics.on_*: warn): the first of each kind is
  // printed and kept in run.json with its full message; every one is counted (run.json
  // warning_counts, carried through checkpoints), and a kind that came again gets a summary
  // line at the end.
  struct Tally {
    const char* key;
    const char* what;
    long count = 0;
    bool shown = false;  // printed by this process
    long last_step = 0;
    double last_time = 0.0;
  };
  std::array<Tally, 3> tally{{{"lost_particles", "particles left the domain beyond the limit"},
                              {"ppe_failure", "the pressure solve did not converge"},
                              {"courant_violation", "the Courant number stayed above 1"}}};
  std::vector<std::string> warnings;
  const std::optional<long> checkpoint_every = c.output.checkpoint_every;
  // The driver's counters travel in the checkpoint, so a restarted run writes the same frames.
  auto checkpoint = [&]() {
    SimState<D> st = sim.state();
    st.driver = {static_cast<double>(frame),           static_cast<double>(next_frame),
                 static_cast<double>(ppe_iters_since), static_cast<double>(steps_since),
                 static_cast<double>(total_iters),     quiet_since};
    for (const auto& t : tally) st.driver.push_back(static_cast<double>(t.count));
    last_checkpoint = io::write_checkpoint<D>(dir, st);
    sim.checkpointed();
    return last_checkpoint;
  };
  // Checkpoints of older versions carry 6 driver values (no warning counts).
  bool resumed = false;  // the driver's counters come from the checkpoint
  if (restored && (restored->driver.size() == 6 || restored->driver.size() == 6 + tally.size())) {
    resumed = true;
    frame = static_cast<int>(restored->driver[0]);
    next_frame = static_cast<long>(restored->driver[1]);
    ppe_iters_since = static_cast<long>(restored->driver[2]);
    steps_since = static_cast<long>(restored->driver[3]);
    total_iters = static_cast<long>(restored->driver[4]);
    quiet_since = restored->driver[5];
    for (size_t k = 0; k + 6 < restored->driver.size(); ++k)
      tally[k].count = static_cast<long>(restored->driver[6 + k]);
  }
  // The preconditioner of the last step taken here; before any (a restart at its end), what
  // auto stands for with the particles there are.
  config::Preconditioner used_pc =
      pressure::pick_preconditioner<D>(c.numerics.preconditioner, sim.particles().kind);
  g_stop_signal.store(0);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  int stop_signal = 0;
  try {
    if (!resumed) write_output();  // the initial frame
    while (sim.time() < end - 1e-12 * end) {
      if (c.max_steps && sim.steps() >= *c.max_steps) break;
      // Steps are not shortened to land on output times (that perturbs the pressure, whose
      // source terms scale with 1/dt^2): a frame is written at the first step past its time.
      const auto rep = sim.advance(end);
      total_iters += rep.ppe_iterations;
      used_pc = rep.preconditioner;
      ppe_iters_since += rep.ppe_iterations;
      ++steps_since;
      if (sim.time() >= next_frame * interval - 1e-9 * interval ||
          sim.time() >= end - 1e-12 * end) {
        write_output();
        while (next_frame * interval <= sim.time() + 1e-9 * interval) ++next_frame;
      }
      if (c.settle.enabled && der.count_by_kind[1] > 0) {
        if (rep.max_solid_speed >= c.settle.max_speed) {
          quiet_since = -1.0;
        } else if (quiet_since < 0) {
          quiet_since = sim.time();
        } else if (sim.time() - quiet_since >= c.settle.hold) {
          settled = true;
          write_output();
          break;
        }
      }
      for (const auto& w : rep.warnings) {
        auto t = std::find_if(tally.begin(), tally.end(),
                              [&](const Tally& x) { return w.key == x.key; });
        if (t == tally.end()) throw std::logic_error("run: unknown warning kind " + w.key);
        ++t->count;
        t->last_step = sim.steps();
        t->last_time = sim.time();
        if (t->shown) continue;
        t->shown = true;
        warnings.push_back(w.message);
        fmt::print(stderr, "{}talus: warning: {}\n", tty ? "\n" : "", w.message);
      }
      if (checkpoint_every && sim.steps() % *checkpoint_every == 0) checkpoint();
      if ((stop_signal = g_stop_signal.load()) != 0) {
        const auto path = checkpoint();
        if (tty) fmt::print(stderr, "\n");
        fmt::print(stderr,
                   "talus: stopped by signal {} at step {}, t = {} s; checkpoint {}\n"
                   "  continue with: talus run {} --out {} --restart\n",
                   stop_signal, sim.steps(), sim.time(), path, opt.case_file, dir);
        break;
      }
      if (tty && Clock::now() - last_print > std::chrono::milliseconds(250)) {
        last_print = Clock::now();
        const double wall = std::chrono::duration<double>(last_print - wall0).count();
        const double frac = sim.time() / end;
        fmt::print(stderr,
                   "\r  t = {:.4f} s ({:5.1f} %)  step {}  dt {:.2e} s  CFL {:.2f}  PPE {} it  "
                   "wall {}  left {}   ",
                   sim.time(), 100 * frac, sim.steps(), rep.dt, rep.courant, rep.ppe_iterations,
                   hms(wall), hms(frac > 0 ? wall * (1 - frac) / frac : NAN));
      }
    }
    // A run stopped before its end time (--max-steps, a signal) ends with a frame of its last
    // state, and with a checkpoint when checkpoints are on.
    if (!settled && (pvd.entries().empty() || pvd.entries().back().first < sim.time()))
      write_output();
    if (checkpoint_every && !stop_signal) checkpoint();
  } catch (const NumericalError& e) {
    failure = e.what();
    exit_code = Numerical;
    // The state the failing step left is not a frame of the series (the PVD keeps its good
    // frames); it is written beside it, with the particles the error names.
    try {
      io::write_vtu<D>(dir + "/failure_state.vtu", sim.particles(), sim.time());
      failure += fmt::format("\n  state at the failure: {}/failure_state.vtu", dir);
      if (!pvd.entries().empty())
        failure += fmt::format("; last good frame: {}/{} (t = {} s)", dir,
                               pvd.entries().back().second, pvd.entries().back().first);
      if (!sim.offenders().empty()) {
        io::ExtraScalars extra;
        if (!sim.offender_value_name().empty())
          extra.emplace_back(sim.offender_value_name(), &sim.offender_values());
        io::write_vtu<D>(dir + "/failure_particles.vtu", sim.particles(), sim.time(),
                         &sim.offenders(), extra);
        failure += fmt::format("\n  the {} particles concerned: {}/failure_particles.vtu",
                               sim.offenders().size(), dir);
      }
    } catch (const IoError& io) {
      failure += fmt::format("\n  the failure state could not be written: {}", io.what());
    }
  } catch (const IoError& e) {
    // A full disk or a folder gone read-only: the files written before are complete (every
    // write is atomic or a whole appended line); say which, and stop with exit code 3.
    failure = e.what();
    exit_code = IoFailure;
    if (!pvd.entries().empty())
      failure += fmt::format("\n  the last complete frame: {}/{} (t = {} s)", dir,
                             pvd.entries().back().second, pvd.entries().back().first);
    if (!last_checkpoint.empty())
      failure += fmt::format(
          "\n  the newest checkpoint: {} (continue with --restart once the "
          "folder can be written)",
          last_checkpoint);
  }
  for (const auto& t : tally) {
    if (t.count < 2 || !t.shown) continue;
    warnings.push_back(
        fmt::format("{} in {} steps in all (only the first is printed in full), the last at "
                    "step {}, t = {:.6g} s",
                    t.what, t.count, t.last_step, t.last_time));
    fmt::print(stderr, "{}talus: warning: {}\n", tty ? "\n" : "", warnings.back());
  }
  if (tty) fmt::print(stderr, "\n");
  const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();

  const auto& pt = sim.phase_times();
  io::Json run = io::Json::object();
  run.set("version", TALUS_VERSION).set("git_revision", git_revision());
  run.set("command_line", opt.command_line).set("threads", par::max_threads());
  run.set("case", c.name).set("dimension", D);
  run["derived"]
      .set("re_m", der.re)
      .set("n0", der.ref.n0)
      .set("lambda_m2", der.ref.lambda)
      .set("N0", der.ref.count)
      .set("first_dt_s", der.first_dt)
      .set("viscous_dt_limit_s", der.dt_viscous)
      .set("artificial_sound_speed_m_s", der.sound_speed);
  run["particles"]
      .set("fluid", der.count_by_kind[0])
      .set("solid", der.count_by_kind[1])
      .set("wall", der.count_by_kind[2])
      .set("dummy", der.count_by_kind[3])
      .set("lost", sim.lost_total());
  run.set("steps", sim.steps()).set("end_time_s", sim.time()).set("wall_time_s", wall);
  run.set("ppe_iterations_per_step",
          sim.steps() > 0 ? static_cast<double>(total_iters) / sim.steps() : 0.0);
  run.set("ms_per_step", sim.steps() > 0 ? 1e3 * wall / sim.steps() : 0.0);
  // What numerics.preconditioner (auto by default) used in the last step.
  run.set("preconditioner", config::to_string(used_pc));
  run["phase_times_s"]
      .set("neighbors", pt.neighbors)
      .set("explicit_forces", pt.explicit_forces)
      .set("collision", pt.collision)
      .set("density_surface", pt.density_surface)
      .set("ppe_assemble_solve", pt.ppe_assemble_solve)
      .set("corrector", pt.corrector)
      .set("overburden", pt.overburden)
      .set("friction", pt.friction)
      .set("diagnostics", pt.diagnostics);
  // Neighbour searches, and step starts that took the last step's list instead
  // (numerics.neighbor_reuse_weight).
  run["neighbor_lists"]
      .set("searches", sim.neighbor_searches())
      .set("step_starts_reused", sim.neighbor_reuses());
  run["memory"]
      .set("peak_resident_bytes", memory::peak_resident_bytes())
      .set("huge_pages_kernel", memory::huge_page_mode())
      .set("huge_pages_hook", memory::hook_installed())
      .set("huge_pages_requested", memory::hook_installed() && memory::huge_pages_wanted())
      .set("huge_pages_advised_bytes", memory::advised_bytes())
      .set("huge_pages_resident_bytes", memory::huge_page_bytes());
  run.set("pressure", "gauge (0 at the free surface), Pa");
  run.set("status", exit_code != Ok ? "failed"
                    : stop_signal   ? "interrupted"
                    : settled       ? "settled"
                                    : "completed");
  if (opt.restart) run.set("restarted", true);
  run["warnings"] = io::Json::array();
  for (const auto& w : warnings) run["warnings"].push(w);
  run["warning_counts"] = io::Json::object();
  for (const auto& t : tally) run["warning_counts"].set(t.key, t.count);
  if (!failure.empty()) run.set("failure", failure);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  try {
    io::write_file_atomic(dir + "/run.json", run.dump() + "\n");
  } catch (const IoError& e) {
    if (failure.empty()) throw;  // the only failure: main reports it (exit 3)
    failure += fmt::format("\n  run.json could not be written either: {}", e.what());
  }

  if (stop_signal) return 128 + stop_signal;
  if (!failure.empty()) {
    fmt::print(stderr, "talus: {}error: {}\n", exit_code == IoFailure ? "I/O " : "", failure);
    return exit_code;
  }
  if (!opt.quiet) {
    fmt::print(
        "done: {} steps to t = {:.4f} s in {:.2f} s wall ({:.3f} ms/step, {:.1f} PPE it/step), "
        "{} particles lost\n",
        sim.steps(), sim.time(), wall, sim.steps() ? 1e3 * wall / sim.steps() : 0.0,
        sim.steps() ? static_cast<double>(total_iters) / sim.steps() : 0.0, sim.lost_total());
    fmt::print(
        "wrote {}/: particles.pvd + {} particles_NNNNNN.vtu (ParaView time series), "
        "series.csv (time series), case.yaml, case.resolved.yaml, run.json (manifest)\n",
        dir, frame);
  }
  return Ok;
}

}  // namespace

int run(const RunOptions& opt) {
  config::Case c = io::read_case(opt.case_file, opt.overrides);
  if (opt.end_time) c.end_time = *opt.end_time;
  if (opt.output_interval) c.output.interval = *opt.output_interval;
  if (opt.max_steps) c.max_steps = *opt.max_steps;
  if (opt.checkpoint_every)  // the command line wins over the case; 0 turns checkpoints off
    c.output.checkpoint_every =
        *opt.checkpoint_every > 0 ? opt.checkpoint_every : std::optional<long>();
  // The options above are held to the case's own rules (read_case has checked the rest), so that
  // a run never starts from, and writes as case.resolved.yaml, a case that `talus check` or
  // `talus repose` would reject.
  std::vector<std::string> bad;
  for (const auto& issue : config::validate(c))
    bad.push_back(
        fmt::format("{}: {}: found '{}', expected {} (after --end-time / "
                    "--output-interval / --max-steps / --checkpoint-every)",
                    opt.case_file, issue.path, issue.found, issue.expected));
  if (!bad.empty()) throw CaseError(bad);
  if (opt.threads > 0) par::set_threads(opt.threads);

  std::error_code ec;
  if (opt.restart) {
    if (!fs::is_directory(opt.out_dir + "/checkpoints", ec))
      throw IoError(fmt::format("--restart: '{}' holds no checkpoints/ folder", opt.out_dir));
    return c.dimension == 2 ? run_dim<2>(c, opt) : run_dim<3>(c, opt);
  }
  if (fs::exists(opt.out_dir, ec) && !fs::is_directory(opt.out_dir, ec))
    throw IoError(fmt::format("output path '{}' exists and is not a folder", opt.out_dir));
  if (fs::exists(opt.out_dir, ec) && !fs::is_empty(opt.out_dir, ec) && !opt.force)
    throw IoError(
        fmt::format("output folder '{}' is not empty; pass --force to overwrite it", opt.out_dir));
  fs::create_directories(opt.out_dir, ec);
  if (ec)
    throw IoError(fmt::format("cannot create output folder '{}': {}", opt.out_dir, ec.message()));
  if (opt.force) {
    for (const auto& e : fs::directory_iterator(opt.out_dir, ec)) {
      const auto fn = e.path().filename().string();
      if (fn.rfind("particles", 0) == 0 || fn == "series.csv" || fn == "run.json" ||
          fn == "checkpoints")
        fs::remove_all(e.path(), ec);
    }
  }
  return c.dimension == 2 ? run_dim<2>(c, opt) : run_dim<3>(c, opt);
}

}  // namespace talus::app
