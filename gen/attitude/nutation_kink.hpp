// An event during a nutation that the windows do not show: the inertia
// jump changes the nutation's frequency (and the MPA it cones about), but
// the event's own nutation can be far below the one already there, so no
// window's scatter rises, and the step scan leaves out windows where the
// fitted nutation is large.  A single nutation term fitted across the
// event then drifts in phase against the data on both sides of it.  The
// phase of the data against the fitted term, measured in chunks of a few
// nutation periods, is a straight line when one term is right and jumps
// and bends at the event when it is not; the bend is found by a scan over its time.
#pragma once
#include <cstddef>
#include <vector>

#include <Eigen/Dense>

namespace boomtab::att {

struct NutationKink {
  bool found = false;
  double t = 0;     // where the phase bends, s
  double stat = 0;  // chi2 gain of the bend (2 dof), scaled by the line's scatter
  int chunks = 0;   // chunks whose phase was measured
};

// Over samples [i0, i1) at times t: y, the data minus the steady model;
// f1, the fitted nutation; f2, its quadrature (the same term a quarter of a
// cycle on); onset and tau, the fitted term's.  Chunks of `chunk_s` seconds (at least 12 samples
// each); a chunk's phase is used when its 1-sigma is below 0.5 rad, both at the
// amplitude the chunk's fit gives and at the fitted term's own.  `found` when the best bend
// beats the straight line by more than `threshold`.
NutationKink find_nutation_kink(const std::vector<double>& t, const std::vector<Eigen::Vector2d>& y,
                                const std::vector<Eigen::Vector2d>& f1,
                                const std::vector<Eigen::Vector2d>& f2, size_t i0, size_t i1,
                                double onset, double tau, double chunk_s, double threshold);

}  // namespace boomtab::att
