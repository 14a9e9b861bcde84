/* PHI inversion: round trips, the analytic root, Eq. 35 width, the exact
 * interval, clipping at the ends, PHI from two MPAs, and input rules. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "bt_test.h"
#include "lib/fixture.h"

static unsigned char buf[FX_CAP];
static bt_table tab;

static int setup(void **state) {
  (void)state;
  return fx_load_default(&tab, buf, sizeof buf);
}

static double phi_at(unsigned b, int m, double x) {
  double y, dy;
  assert_int_equal(bt_curve_eval(&tab, b, m, BT_Q_PHI, x, &y, &dy), BT_OK);
  return y;
}

/* PHI = A w + B w^2 with w = L - X: the analytic root. */
static double analytic_x(unsigned b, int m, double phi) {
  double c[3];
  fx_abc(b, m, BT_Q_PHI, c);
  return FX_L - (-c[0] + sqrt(c[0] * c[0] + 4.0 * c[1] * phi)) / (2.0 * c[1]);
}

static void round_trip_and_analytic(void **state) {
  static const double xs[] = {0.0, 0.3, 1.0, 2.0, 5.55, 8.0, 12.25, 15.9, FX_L};
  bt_invert_result r;
  unsigned b;
  int m;
  size_t i;
  (void)state;
  for (b = 0; b < 4; b++)
    for (m = 0; m < BT_MODE_COUNT; m++)
      for (i = 0; i < sizeof xs / sizeof xs[0]; i++) {
        double phi = phi_at(b, m, xs[i]), sig = 1e-6;
        assert_int_equal(bt_invert(&tab, b, m, phi, sig, &r), BT_OK);
        assert_near(r.x_m, xs[i], 1e-9);
        assert_near(r.f_b, xs[i] / FX_L, 1e-10);
        assert_int_equal(r.clipped, 0);
        /* the stored (float32) curve against the exact polynomial */
        assert_near(r.x_m, analytic_x(b, m, fx_value(b, 4, m, BT_Q_PHI, xs[i])), 2e-4);
      }
}

static void eq35_and_interval(void **state) {
  static const double xs[] = {0.5, 4.0, 9.3, 14.0};
  bt_invert_result r;
  size_t i;
  (void)state;
  for (i = 0; i < sizeof xs / sizeof xs[0]; i++) {
    double phi = phi_at(1, 0, xs[i]), sig = 2e-5, y, dy;
    assert_int_equal(bt_invert(&tab, 1, BT_MODE_SEVERED, phi, sig, &r), BT_OK);
    assert_int_equal(bt_curve_eval(&tab, 1, 0, BT_Q_PHI, xs[i], &y, &dy), BT_OK);
    assert_near(r.dphi, 3.0 * sig, 0);
    assert_near(r.dphi_dx, dy, 1e-9);
    assert_rel_near(r.dx_3sigma_m, 3.0 * sig / fabs(dy), 1e-6, 1e-9);
    assert_true(r.interval_m[0] <= r.x_m && r.x_m <= r.interval_m[1]);
    assert_true(r.interval_m[0] < r.x_m && r.x_m < r.interval_m[1]);
    assert_near(phi_at(1, 0, r.interval_m[0]), phi + 3.0 * sig, 1e-12);
    assert_near(phi_at(1, 0, r.interval_m[1]), phi - 3.0 * sig, 1e-12);
    /* a smooth curve: the exact interval is close to +- Eq. 35 */
    assert_rel_near(r.interval_m[1] - r.interval_m[0], 2.0 * r.dx_3sigma_m, 0.05, 1e-6);
  }
}

static void clipping_at_the_ends(void **state) {
  bt_invert_result r;
  double phi0 = phi_at(2, 1, 0.0), sig = 1e-5;
  (void)state;
  assert_int_equal(bt_invert(&tab, 2, 1, phi0 + 2.0 * sig, sig, &r), BT_OK);
  assert_near(r.x_m, 0.0, 0);
  assert_int_equal(r.clipped, 1);
  assert_near(r.interval_m[0], 0.0, 0);
  assert_true(r.interval_m[1] > 0.0);
  assert_int_equal(bt_invert(&tab, 2, 1, phi0 + 3.01 * sig, sig, &r), BT_E_NO_SOLUTION);
  assert_int_equal(bt_invert(&tab, 2, 1, -2.0 * sig, sig, &r), BT_OK);
  assert_near(r.x_m, FX_L, 0);
  assert_int_equal(r.clipped, 1);
  assert_near(r.interval_m[1], FX_L, 0);
  assert_int_equal(bt_invert(&tab, 2, 1, -3.01 * sig, sig, &r), BT_E_NO_SOLUTION);
  assert_int_equal(bt_invert(&tab, 2, 1, 0.0, sig, &r), BT_OK);
  assert_near(r.x_m, FX_L, 0);
  assert_int_equal(r.clipped, 0);
  /* a huge sigma: the interval is the whole boom, Eq. 35 capped at L */
  assert_int_equal(bt_invert(&tab, 2, 1, phi0 * 0.5, 1.0, &r), BT_OK);
  assert_near(r.interval_m[0], 0.0, 0);
  assert_near(r.interval_m[1], FX_L, 0);
  assert_near(r.dx_3sigma_m, FX_L, 0);
}

static void input_errors(void **state) {
  bt_invert_result r;
  bt_table empty;
  (void)state;
  assert_int_equal(bt_invert(&tab, 0, 0, NAN, 1e-5, &r), BT_E_INPUT_NONFINITE);
  assert_int_equal(bt_invert(&tab, 0, 0, INFINITY, 1e-5, &r), BT_E_INPUT_NONFINITE);
  assert_int_equal(bt_invert(&tab, 0, 0, -INFINITY, 1e-5, &r), BT_E_INPUT_NONFINITE);
  assert_int_equal(bt_invert(&tab, 0, 0, 0.01, NAN, &r), BT_E_INPUT_NONFINITE);
  assert_int_equal(bt_invert(&tab, 0, 0, 0.01, INFINITY, &r), BT_E_INPUT_NONFINITE);
  assert_int_equal(bt_invert(&tab, 0, 0, 0.01, 0.0, &r), BT_E_SIGMA);
  assert_int_equal(bt_invert(&tab, 0, 0, 0.01, -1e-5, &r), BT_E_SIGMA);
  assert_int_equal(bt_invert(&tab, 0, 0, 0.01, 1e308, &r), BT_E_SIGMA);
  assert_int_equal(bt_invert(&tab, 4, 0, 0.01, 1e-5, &r), BT_E_BOOM_INDEX);
  assert_int_equal(bt_invert(&tab, 0, 2, 0.01, 1e-5, &r), BT_E_MODE);
  assert_int_equal(bt_invert(&tab, 0, -1, 0.01, 1e-5, &r), BT_E_MODE);
  assert_int_equal(bt_invert(NULL, 0, 0, 0.01, 1e-5, &r), BT_E_NULL);
  assert_int_equal(bt_invert(&tab, 0, 0, 0.01, 1e-5, NULL), BT_E_NULL);
  memset(&empty, 0, sizeof empty);
  assert_int_equal(bt_invert(&empty, 0, 0, 0.01, 1e-5, &r), BT_E_NOT_LOADED);
}

static void phi_from_mpa(void **state) {
  double z[3] = {0, 0, 1}, a[3], phi;
  const double ang = 1e-5;
  (void)state;
  a[0] = sin(ang) * 0.6;
  a[1] = sin(ang) * 0.8;
  a[2] = cos(ang);
  assert_int_equal(bt_phi_from_mpa(z, a, &phi), BT_OK);
  assert_near(phi, ang, 1e-18);
  /* not unit, tiny and huge */
  {
    double zt[3] = {0, 0, 1e-300}, ah[3] = {a[0] * 1e300, a[1] * 1e300, a[2] * 1e300};
    assert_int_equal(bt_phi_from_mpa(zt, ah, &phi), BT_OK);
    assert_near(phi, ang, 1e-18);
  }
  assert_int_equal(bt_phi_from_mpa(a, a, &phi), BT_OK);
  assert_near(phi, 0.0, 0);
  {
    double m[3] = {-a[0], -a[1], -a[2]}, x[3] = {1, 0, 0}, y[3] = {0, 2, 0};
    assert_int_equal(bt_phi_from_mpa(a, m, &phi), BT_OK);
    assert_near(phi, 3.14159265358979323846, 1e-15);
    assert_int_equal(bt_phi_from_mpa(x, y, &phi), BT_OK);
    assert_near(phi, 1.57079632679489661923, 1e-15);
  }
  {
    double zero[3] = {0, 0, 0}, nan3[3] = {0, NAN, 1}, inf3[3] = {INFINITY, 0, 1};
    assert_int_equal(bt_phi_from_mpa(zero, a, &phi), BT_E_ZERO_VECTOR);
    assert_int_equal(bt_phi_from_mpa(a, zero, &phi), BT_E_ZERO_VECTOR);
    assert_int_equal(bt_phi_from_mpa(nan3, a, &phi), BT_E_INPUT_NONFINITE);
    assert_int_equal(bt_phi_from_mpa(a, inf3, &phi), BT_E_INPUT_NONFINITE);
    assert_int_equal(bt_phi_from_mpa(NULL, a, &phi), BT_E_NULL);
    assert_int_equal(bt_phi_from_mpa(a, a, NULL), BT_E_NULL);
  }
}

/* bt_eval of a single broken boom and bt_invert of the resulting PHI must
 * agree: the location read back is where the boom was cut. */
static void forward_then_inverse(void **state) {
  bt_invert_result r;
  double f;
  (void)state;
  for (f = 0.05; f < 1.0; f += 0.1) {
    double phi = phi_at(3, 0, f * FX_L);
    assert_int_equal(bt_invert(&tab, 3, 0, phi, 5e-6, &r), BT_OK);
    assert_near(r.f_b, f, 1e-10);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(round_trip_and_analytic),
      cmocka_unit_test(eq35_and_interval),
      cmocka_unit_test(clipping_at_the_ends),
      cmocka_unit_test(input_errors),
      cmocka_unit_test(phi_from_mpa),
      cmocka_unit_test(forward_then_inverse),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
