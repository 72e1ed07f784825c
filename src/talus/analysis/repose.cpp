#include "talus/analysis/repose.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

namespace talus::analysis {

namespace {
struct Fit {
  double slope = 0.0, r2 = 0.0;
  int n = 0;
};

Fit line_fit(const std::vector<std::array<double, 2>>& p, double h_lo, double h_hi) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  int n = 0;
  for (const auto& [x, h] : p) {
    if (h < h_lo || h > h_hi) continue;
    sx += x;
    sy += h;
    sxx += x * x;
    sxy += x * h;
    syy += h * h;
    ++n;
  }
  Fit f;
  f.n = n;
  if (n < 2) return f;
  const double vx = sxx - sx * sx / n, vy = syy - sy * sy / n, cxy = sxy - sx * sy / n;
  if (vx <= 0) return f;
  f.slope = cxy / vx;
  f.r2 = vy > 0 ? cxy * cxy / (vx * vy) : 1.0;
  return f;
}

double angle(double slope) {
  return std::atan(std::abs(slope)) * 180.0 / std::numbers::pi;
}
}  // namespace

namespace {
// Particles of the deposit: the largest group of particles linked by distances below 1.5 l0.
// Strays (thrown out of the pile, or a few left stuck high on a wall) would otherwise set the
// deposit's height or its toe on their own.
std::vector<char> in_deposit(const std::vector<double>& xs, const std::vector<double>& ys,
                             double l0) {
  const double reach = 1.5 * l0;
  auto cell = [&](double v) { return static_cast<long long>(std::floor(v / reach)); };
  auto key = [](long long a, long long b) { return a * 1000003LL + b; };
  std::unordered_map<long long, std::vector<size_t>> grid;
  for (size_t i = 0; i < xs.size(); ++i) grid[key(cell(xs[i]), cell(ys[i]))].push_back(i);
  std::vector<size_t> parent(xs.size());
  for (size_t i = 0; i < xs.size(); ++i) parent[i] = i;
  auto root = [&](size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (size_t i = 0; i < xs.size(); ++i)
    for (long long a = -1; a <= 1; ++a)
      for (long long b = -1; b <= 1; ++b) {
        const auto it = grid.find(key(cell(xs[i]) + a, cell(ys[i]) + b));
        if (it == grid.end()) continue;
        for (size_t j : it->second) {
          const double dx = xs[j] - xs[i], dy = ys[j] - ys[i];
          if (j > i && dx * dx + dy * dy < reach * reach) parent[root(j)] = root(i);
        }
      }
  std::unordered_map<size_t, size_t> size;
  size_t best = 0, best_size = 0;
  for (size_t i = 0; i < xs.size(); ++i) {
    const size_t r = root(i), n = ++size[r];
    if (n > best_size || (n == best_size && r < best)) best = r, best_size = n;
  }
  std::vector<char> keep(xs.size(), 0);
  for (size_t i = 0; i < xs.size(); ++i) keep[i] = root(i) == best;
  return keep;
}
}  // namespace

ReposeResult repose_angle(const std::vector<double>& xs_all, const std::vector<double>& ys_all,
                          const ReposeOptions& opt) {
  if (xs_all.empty()) throw std::invalid_argument("repose: no solid particles");
  const double l0 = opt.l0;
  const auto keep = in_deposit(xs_all, ys_all, l0);
  std::vector<double> xs, ys;
  for (size_t i = 0; i < xs_all.size(); ++i)
    if (keep[i]) {
      xs.push_back(xs_all[i]);
      ys.push_back(ys_all[i]);
    }
  const int strays = static_cast<int>(xs_all.size() - xs.size());
  const double xmin = *std::min_element(xs.begin(), xs.end());
  const double xmax = *std::max_element(xs.begin(), xs.end());
  const int bins = static_cast<int>(std::floor((xmax - xmin) / l0)) + 1;
  std::vector<double> top(static_cast<size_t>(bins), -1e300);
  for (size_t i = 0; i < xs.size(); ++i) {
    const int b = std::min(bins - 1, static_cast<int>(std::floor((xs[i] - xmin) / l0 + 0.5)));
    top[b] = std::max(top[b], ys[i] + 0.5 * l0 - opt.floor);
  }
  // Deposit: from the highest bin, extend to both sides while bins are occupied; the toe is on
  // the side away from the highest point's nearer end (the pile leans on the wall side).
  const int peak = static_cast<int>(std::max_element(top.begin(), top.end()) - top.begin());
  int a = peak, b = peak;
  while (a > 0 && top[a - 1] > -1e299) --a;
  while (b < bins - 1 && top[b + 1] > -1e299) ++b;
  ReposeResult r;
  r.strays = strays;
  r.height = top[peak];
  for (int k = a; k <= b; ++k) r.profile.push_back({xmin + k * l0, top[k]});
  r.toe_x = xmin + b * l0 + 0.5 * l0;
  const double H = r.height;
  const Fit all = line_fit(r.profile, opt.lo * H, opt.hi * H);
  const Fit up = line_fit(r.profile, 0.5 * H, opt.hi * H);
  const Fit low = line_fit(r.profile, opt.lo * H, 0.5 * H);
  r.angle_deg = angle(all.slope);
  r.upper_angle_deg = angle(up.slope);
  r.lower_angle_deg = angle(low.slope);
  r.r2 = all.r2;
  r.fit_points = all.n;
  r.fit_x0 = 1e300;
  r.fit_x1 = -1e300;
  for (const auto& [x, h] : r.profile)
    if (h >= opt.lo * H && h <= opt.hi * H) {
      r.fit_x0 = std::min(r.fit_x0, x);
      r.fit_x1 = std::max(r.fit_x1, x);
    }
  if (all.n < 2) {
    // No bin, or one, between lo and hi of the height: the surface drops from above hi to below
    // lo within a bin or two (a standing face), no slope to fit.
    r.angle_deg = 90.0;
    r.fit_x0 = r.fit_x1 = xmin + peak * l0;
  }
  r.wedge = all.n >= 5 && all.r2 >= 0.95;
  return r;
}

}  // namespace talus::analysis
