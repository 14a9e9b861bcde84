// The operator's pictures of an attitude Estimate (gnuplot, pngcairo),
// each fed from a data file written beside it:
//   attitude_spin_axis.png  the body-frame spin axis over time (OCS tilt
//                           angles), with the segments' MPAs and the events;
//   attitude_nutation.png   the nutation half-angle over time, log scale,
//                           measured per window and fitted (the decay);
//   attitude_mpa.png        each segment's MPA with its 3-sigma ellipses
//                           (random part, and with the alignment floor).
// gnuplot runs in `dir` with relative file names, so no part of a path is
// ever read as gnuplot syntax.
#pragma once
#include <string>
#include <vector>

#include "attitude/estimate.hpp"

namespace boomtab::att {

// Returns the PNG paths.  `truth` (optional): true MPAs to mark, one per segment.
std::vector<std::string> write_attitude_plots(const Estimate& e, const std::string& dir,
                                              const std::vector<Eigen::Vector3d>& truth = {});

}  // namespace boomtab::att
