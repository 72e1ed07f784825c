#pragma once
// Helpers for the verification tests: run a shipped case in-process and sample it.
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "talus/analysis/repose.hpp"
#include "talus/io/case_reader.hpp"
#include "talus/solver/simulation.hpp"

namespace talus::verify {

inline std::string case_path(const std::string& rel) {
  return std::string(TALUS_SOURCE_DIR) + "/cases/" + rel;
}
inline std::string data_path(const std::string& file) {
  return std::string(TALUS_SOURCE_DIR) + "/../shared/data/" + file;
}

// Two-column CSV with '#' comments and a header line.
inline std::vector<std::pair<double, double>> read_xy(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::pair<double, double>> v;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::istringstream s(line);
    double a, b;
    char comma;
    if (s >> a >> comma >> b) v.emplace_back(a, b);
  }
  return v;
}

// Linear interpolation in a sampled series (t ascending).
inline double interp(const std::vector<double>& t, const std::vector<double>& y, double at) {
  if (at <= t.front()) return y.front();
  for (size_t i = 1; i < t.size(); ++i)
    if (at <= t[i]) return y[i - 1] + (y[i] - y[i - 1]) * (at - t[i - 1]) / (t[i] - t[i - 1]);
  return y.back();
}

// The repose analysis of the solid particles of a 2D run (bins of width l0).
inline analysis::ReposeResult solid_slope(const Simulation<2>& sim, double l0) {
  const auto& ps = sim.particles();
  std::vector<double> xs, ys;
  for (Index i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == config::Kind::Solid) {
      xs.push_back(ps.x[i][0]);
      ys.push_back(ps.x[i][1]);
    }
  analysis::ReposeOptions opt;
  opt.l0 = l0;
  return analysis::repose_angle(xs, ys, opt);
}

// Advances sim step by step until its time reaches `end` (advance() does not step past it
// unless the case fixes dt).
template <int D>
void run_to(Simulation<D>& sim, double end) {
  while (sim.time() < end - 1e-12) sim.advance(end);
}

// Runs sim to `end`, calling sample(sim) at t = 0 and after the first step past every multiple
// of `every` seconds (steps are not shortened to hit sample times, as in `talus run`).
template <int D>
void run_sampled(Simulation<D>& sim, double end, double every,
                 const std::function<void(const Simulation<D>&)>& sample) {
  sample(sim);
  long k = 1;
  while (sim.time() < end - 1e-12) {
    sim.advance(end);
    if (sim.time() >= k * every - 1e-12) {
      sample(sim);
      while (k * every <= sim.time() + 1e-12) ++k;
    }
  }
}

}  // namespace talus::verify
