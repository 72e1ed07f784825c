#pragma once
// Angle of repose of a settled 2D deposit (method.md section 8, paper figs. 5-6).
//
// The free-surface profile is the upper envelope of the solid particles, h(x) = the highest
// particle top (centre + l0/2) in each x bin of width l0. The deposit is the run of occupied
// bins from the bin at the wall side (the highest bin) to the toe (the first empty bin or the
// last bin). The angle is the slope of a least-squares line through h(x) over the bins whose
// height lies between lo and hi fractions of the deposit height (default 15 % - 85 %): the
// slope part, without the flat top and the toe. The upper- and lower-half angles fit the same
// way over [50 %, hi] and [lo, 50 %].
#include <array>
#include <string>
#include <vector>

namespace talus::analysis {

struct ReposeOptions {
  double l0 = 0.005;   // m, bin width
  double floor = 0.0;  // m, floor height (deposit heights are measured from it)
  double lo = 0.15;    // fraction of the deposit height where the fit starts (toe side)
  double hi = 0.85;    // fraction where it ends (top side)
};

struct ReposeResult {
  double angle_deg = 0.0;             // fitted slope angle
  double upper_angle_deg = 0.0;       // over [50 %, hi]
  double lower_angle_deg = 0.0;       // over [lo, 50 %]
  double height = 0.0;                // m, deposit height above the floor
  double toe_x = 0.0;                 // m, end of the deposit (outer face of the last bin)
  double fit_x0 = 0.0, fit_x1 = 0.0;  // m, x range of the fit
  double r2 = 0.0;                    // coefficient of determination of the fit
  int fit_points = 0;
  bool wedge = false;  // a straight slope: r2 >= 0.95 and at least 5 fit points
  int strays = 0;      // particles left out: not linked to the deposit within 1.5 l0
  std::vector<std::array<double, 2>> profile;  // (x bin centre, h) over the deposit
};

// xs, ys: positions of the solid particles (m). Throws std::invalid_argument when empty.
ReposeResult repose_angle(const std::vector<double>& xs, const std::vector<double>& ys,
                          const ReposeOptions& opt);

}  // namespace talus::analysis
