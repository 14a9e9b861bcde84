#include "model/sample_states.hpp"

#include <random>

namespace boomtab {

std::vector<State> random_boom_states(const Spacecraft& sc, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<State> out;
  for (int k = 0; k < n; ++k) {
    State st = intact_state(sc, u(rng));
    for (auto& b : st.booms) {
      b.fraction = u(rng) < 0.4 ? 1.0 : u(rng);
      b.mode = u(rng) < 0.3 ? BoomMode::Undeployed : BoomMode::Severed;
    }
    out.push_back(st);
  }
  return out;
}

std::vector<State> robustness_grid(const Spacecraft& sc) {
  std::vector<BoomState> levels;
  for (double f : {0.0, 0.25, 0.5, 0.99})
    for (BoomMode m : {BoomMode::Severed, BoomMode::Undeployed}) levels.push_back({f, m});
  levels.push_back({1.0, BoomMode::Severed});  // intact: the mode makes no difference
  const size_t nb = sc.booms.size(), nl = levels.size();
  size_t count = 1;
  for (size_t i = 0; i < nb; ++i) count *= nl;
  std::vector<State> out;
  for (double fuel : {0.0, 0.3, 1.0})
    for (size_t code = 0; code < count; ++code) {
      State st = intact_state(sc, fuel);
      size_t c = code;
      for (size_t b = 0; b < nb; ++b, c /= nl) st.booms[b] = levels[c % nl];
      out.push_back(st);
    }
  return out;
}

}  // namespace boomtab
