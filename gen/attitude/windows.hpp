// Windows of about one spin period (at least eight samples), each fitted
// with a steady rotation: the body axis m and the inertial axis H that
// best satisfy R_i m = H (the top singular pair of the mean rotation
// matrix; exact least squares in the chordal metric).  The scatter of the
// samples about that fit is the noise in a steady window and noise plus
// nutation in a nutating one; windows are where disturbances are found.
#pragma once
#include <vector>

#include "attitude/prepare.hpp"

namespace boomtab::att {

struct Window {
  size_t i0 = 0, i1 = 0;  // samples [i0, i1)
  double t0 = 0, t1 = 0;  // its time bin
  bool usable = false;    // enough samples spread over the spin phase
  Eigen::Vector3d m = Eigen::Vector3d::UnitZ(), H = Eigen::Vector3d::UnitZ();
  Eigen::Vector2d mu = Eigen::Vector2d::Zero();  // gnomonic coordinates of m
  Eigen::Vector2d ss = Eigen::Vector2d::Zero();  // sum of squared residuals per axis
  double z = 0;  // excess scatter over the noise, standard units (set by score_windows)
  bool nutating = false;
  int n() const { return static_cast<int>(i1 - i0); }
};

std::vector<Window> make_windows(const Prepared& p);

// z = (chi2 - nu) / sqrt(2 nu), chi2 of the residuals with per-axis noise
// `sigma` (rad), nu = 2 n - 4; nutating when z > z_threshold.
void score_windows(std::vector<Window>& w, const Eigen::Vector2d& sigma, double z_threshold);

// Per-axis noise from the windows: the 10th percentile of the per-window
// variance, corrected to a mean (chi-square with about n - 2 dof per axis);
// robust to a nutation that lasts over most of the file.
Eigen::Vector2d noise_from_windows(const std::vector<Window>& w);

// The steady-rotation fit over samples [i0, i1): m (body), H (inertial),
// the second singular value (phase spread: near 0 when the samples cover
// the spin, near 1 when they all sit at one phase).
struct SteadyFit {
  Eigen::Vector3d m, H;
  double s2 = 1;
};
SteadyFit steady_fit(const Prepared& p, size_t i0, size_t i1);

}  // namespace boomtab::att
