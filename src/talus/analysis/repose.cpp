#include "talus/analysis/repose.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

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

ReposeResult repose_angle(const std::vector<double>& xs, const std::vector<double>& ys,
                          const ReposeOptions& opt) {
  if (xs.empty()) throw std::invalid_argument("repose: no solid particles");
  const double l0 = opt.l0;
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
