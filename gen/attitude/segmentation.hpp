// Finding disturbances: nutation onsets from the windows (a nutating window
// after a quiet one, or a sudden rise of the excess scatter), placed by the
// change-point fit; and steps of the MPA too small to show a nutation,
// from the windowed means of the model's residuals (binary segmentation
// with a scan threshold that pays for looking everywhere).
#pragma once
#include <cmath>
#include <vector>

#include "attitude/changepoint.hpp"
#include "attitude/windows.hpp"

namespace boomtab::att {

struct Onset {
  size_t w_first = 0;  // first window that shows it
  size_t k = 0;        // first sample after the onset
  double t = 0, sigma_t = 0, lo = 0, hi = 0;
  double lo3 = NAN, hi3 = NAN;  // 99.73 % interval (from the final scan; NaN before it)
  bool from_scan = false;       // a step without a visible nutation
  bool has_nut = true;
  double tau = 0, lambda = 0, kappa = 0;  // nutation parameters (guesses, then fitted)
};

// Onsets from nutating windows, in time order, not yet placed; also whether
// the file starts nutating.
std::vector<Onset> onset_candidates(const std::vector<Window>& ws, double z_threshold,
                                    bool* initial_nutation);

// Onsets the current model does not explain: windows whose residual scatter
// rises well above the three before them, away from the samples in `avoid`.
std::vector<Onset> residual_onsets(const std::vector<Window>& ws,
                                   const std::vector<Eigen::Vector2d>& resid,
                                   const Eigen::Vector2d& sigma, double z_threshold,
                                   const std::vector<size_t>& avoid);

// Places onset `o` (sets k, t, sigma_t, lo, hi, tau, lambda); false when
// the stretch around it is too short to tell.  `prev_k`, `next_k`: the
// neighbouring onsets' samples (or 0 and n), which bound the stretch.
bool place_onset(const Prepared& p, const std::vector<Window>& ws, const Eigen::Vector2d& sigma,
                 size_t prev_k, size_t next_k, size_t max_samples, Onset* o);

// Steps in the windowed residual means within samples [i0, i1), away from
// the samples in `avoid` (existing onsets) and from windows where the fitted
// nutation `nut` is above three times the noise; each onset returned is placed.
std::vector<Onset> scan_steps(const Prepared& p, const std::vector<Window>& ws,
                              const std::vector<Eigen::Vector2d>& resid,
                              const std::vector<Eigen::Vector2d>& nut, const Eigen::Vector2d& sigma,
                              size_t i0, size_t i1, const std::vector<size_t>& avoid,
                              double threshold, size_t max_samples);

}  // namespace boomtab::att
