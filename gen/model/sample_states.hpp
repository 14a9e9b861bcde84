// State sets shared by the solver benchmark, the robustness sweep and their
// tests, so the command and the tests judge the same states.
#pragma once
#include <vector>

#include "model/solver.hpp"

namespace boomtab {

// Random multi-boom states: fill uniform in [0, 1]; each boom intact with
// probability 0.4, else a uniform fraction; undeployed with probability 0.3.
std::vector<State> random_boom_states(const Spacecraft& sc, int n, unsigned seed);

// The robustness grid: every boom at 0, 0.25, 0.5, 0.99 (severed or
// undeployed) or 1, for fill 0, 0.3 and 1 (9^booms x 3 distinct states).
std::vector<State> robustness_grid(const Spacecraft& sc);

}  // namespace boomtab
