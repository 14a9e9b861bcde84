// Pieces of the diagnosis plots (plots.cpp, plots_break.cpp): each appends
// its gnuplot commands to one script and writes its data file.
#pragma once
#include <string>

#include "diagnose/diagnosis.hpp"

namespace boomtab::diag {

// A gnuplot single-quoted string: a quote doubled, nothing substituted.
std::string q(const std::string& s);
// Log-axis tics at 1, 2, 5 times the powers of ten in [lo, hi].
std::string ticks_125(double lo, double hi);

// `dir`: the plot directory; `stem`: the file prefix in it ("diagnosis"),
// the names the script uses (gnuplot runs in dir).
std::string plots_candidates(const std::string& dir, const std::string& stem, const Diagnosis& d,
                             std::string& gp);
std::string plots_breaks(const std::string& dir, const std::string& stem, const Spacecraft& sc,
                         const ObsSet& obs, const Diagnosis& d, double floor_mdeg,
                         const std::string& model, std::string& gp);

}  // namespace boomtab::diag
