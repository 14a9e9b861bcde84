// The phase-bend scan of gen/attitude/nutation_kink.cpp on synthetic
// nutations: a cone whose frequency changes by 0.3 % at an event (and whose
// phase jumps there) against one term fitted at the mean frequency, and the
// same term against data at its own frequency.  The bend must be found
// within two chunks of the event in the first, and not in the second.
// C++ headers first: cmocka's macros (fail, ...) clash with libstdc++.
#include <cmath>
#include <random>
#include <vector>

#include "attitude/nutation_kink.hpp"

#include "bt_test.h"

using namespace boomtab::att;

namespace {

constexpr double kTau = 1800, kAmp = 1e-3, kNoise = 1.4e-4;  // s, rad, rad per axis

struct Series {
  std::vector<double> t;
  std::vector<Eigen::Vector2d> y, f1, f2;
};

// 1 Hz for 6000 s.  The data: frequency lambda_1 before t_event, lambda_2
// after with a phase jump `jump`; the fitted term: lambda_fit throughout.
Series make(double lambda_1, double lambda_2, double t_event, double jump, double lambda_fit) {
  Series s;
  std::mt19937_64 rng(94);
  std::normal_distribution<double> noise(0, kNoise);
  for (int i = 0; i < 6000; ++i) {
    const double t = i, e = kAmp * std::exp(-t / kTau);
    const double ph =
        t < t_event ? lambda_1 * t : lambda_1 * t_event + jump + lambda_2 * (t - t_event);
    s.t.push_back(t);
    s.y.push_back(Eigen::Vector2d(e * std::cos(ph) + noise(rng), e * std::sin(ph) + noise(rng)));
    const double pf = lambda_fit * t;
    s.f1.push_back(Eigen::Vector2d(e * std::cos(pf), e * std::sin(pf)));
    s.f2.push_back(Eigen::Vector2d(-e * std::sin(pf), e * std::cos(pf)));
  }
  return s;
}

NutationKink scan(const Series& s, double lambda_fit) {
  return find_nutation_kink(s.t, s.y, s.f1, s.f2, 0, s.t.size(), 0, kTau, 4 * 2 * M_PI / lambda_fit,
                            25);
}

}  // namespace

static void bend_found_at_a_frequency_change(void** state) {
  (void)state;
  const double l1 = 0.2898, l2 = 0.2889, lf = 0.5 * (l1 + l2), t_event = 2260;
  const Series s = make(l1, l2, t_event, 0.3, lf);
  const NutationKink k = scan(s, lf);
  print_message("bend at %.1f s (event %.0f), chi2 %.3g over %d chunks\n", k.t, t_event, k.stat,
                k.chunks);
  assert_true(k.found);
  assert_near(k.t, t_event, 2 * 4 * 2 * M_PI / lf);
}

static void no_bend_at_one_frequency(void** state) {
  (void)state;
  const double l = 0.2898;
  const Series s = make(l, l, 1e9, 0, l);
  const NutationKink k = scan(s, l);
  print_message("chi2 %.3g over %d chunks\n", k.stat, k.chunks);
  assert_true(k.chunks >= 8);
  assert_false(k.found);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(bend_found_at_a_frequency_change),
      cmocka_unit_test(no_bend_at_one_frequency),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
