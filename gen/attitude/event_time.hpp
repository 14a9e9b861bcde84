// When a disturbance happened, with a calibrated uncertainty: a likelihood
// scan over the split between two fitted blocks.
//
// The change-point fit that first places an onset (changepoint.hpp) works
// on a short stretch with simple models on both sides, and for a weak step
// found by the scan that stretch can miss the step by several spin periods.
// Once the whole file is fitted, each side's full model (its MPA, its H
// with the drift, the nutations it holds, extrapolated a little past its
// end) predicts every sample of a wide stretch around the boundary, so the
// chi^2 of "the event happened between samples c - 1 and c" is exact for
// every split c from prefix sums.  exp(-chi^2 / 2) times the time between
// the two samples (a flat prior in time) is the posterior of the event
// time; its median is the time reported and its central 68.27 % and
// 99.73 % intervals are the uncertainty (uniform within a split's
// interval, so an event that is sharp to one sample spacing reports that
// spacing, honestly).  The other parameters are held at their fitted
// values, which is exact to first order when the stretch the split moves
// over is short next to the segments.
#pragma once
#include "attitude/linear_fit.hpp"

namespace boomtab::att {

struct EventTime {
  bool ok = false;
  size_t k = 0;             // split holding the median: first sample after the event
  double t = 0;             // posterior median, s since the epoch
  double sigma = 0;         // posterior standard deviation, s
  double lo = 0, hi = 0;    // central 68.27 % interval
  double lo3 = 0, hi3 = 0;  // central 99.73 % interval
};

// The boundary between blocks b - 1 and b of a fitted spec; the splits
// scanned lie in [lo, hi] (sample indices, lo > blocks[b - 1].i0,
// hi < blocks[b].i1).  `chi2_scale` divides the chi^2 (the noise scale
// when the file's sigma_arcsec understates the residuals).
EventTime scan_event_time(const Prepared& p, const ModelSpec& s, const LinearFit& f,
                          const NoiseModel& nm, size_t b, size_t lo, size_t hi, double chi2_scale);

}  // namespace boomtab::att
