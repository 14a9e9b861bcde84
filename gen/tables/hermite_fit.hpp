// Least-squares fits of cubic Hermite curves on fixed knots (Ceres), with
// monotonicity imposed by construction where the model is monotone.
#pragma once
#include <vector>

#include "tables/table_image.hpp"

namespace boomtab {

// Value and d/dx of a cubic Hermite curve at x (clamped to the knot range).
double hermite_eval(const std::vector<double>& knots, const HermiteCurve& c, double x,
                    double* dydx = nullptr);

struct FitSamples {
  std::vector<double> x, y;
};

// Fit a curve to samples. monotone = +1 / -1 parameterises the knot
// increments as squares (never of the wrong sign) and each derivative as a
// fraction in (0, 1) of 3 x the smaller neighbouring secant (the
// Fritsch-Carlson sufficient condition), so the fitted curve is monotone
// whatever the optimiser does. monotone = 0: values and derivatives free.
// `scale` normalises the residuals (units of y). `init` gives a start;
// pin_last (monotone only) holds the value at the last knot at init's.
HermiteCurve fit_hermite(const std::vector<double>& knots, const FitSamples& s, int monotone,
                         double scale, const HermiteCurve& init, bool pin_last = false);

// A start for the fit: the samples at the knots (nearest sample) with
// derivatives from the neighbouring samples.
HermiteCurve hermite_start(const std::vector<double>& knots, const FitSamples& s);

}  // namespace boomtab
