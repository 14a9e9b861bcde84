/* Forward evaluation against the fixture's analytic curves, the eigen
 * solver against known matrices, and every input rule's error code. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "bt_test.h"
#include "lib/fixture.h"
#include "lib/frame_check.h"

#define NB 4u
static unsigned char buf[FX_CAP];
static bt_table tab;

static int setup(void **state) {
  (void)state;
  return fx_load_default(&tab, buf, sizeof buf);
}

/* Expected values in pair-grid order (tx, ty, cm, J) for one boom at X. */
static void expect_boom(uint32_t b, int m, double x, double v[BT_PQ_COUNT]) {
  double u[3], w[3], t1 = fx_value(b, NB, m, BT_Q_TAU1, x), t2 = fx_value(b, NB, m, BT_Q_TAU2, x);
  int q;
  fx_frame(b, NB, u, w);
  v[0] = t1 * u[0] + t2 * w[0];
  v[1] = t1 * u[1] + t2 * w[1];
  for (q = BT_Q_CMX; q < BT_Q_COUNT; q++) v[q - 1] = fx_value(b, NB, m, q, x);
}

static void intact_expect(double v[BT_PQ_COUNT]) {
  int i;
  v[0] = FX_TX0;
  v[1] = FX_TY0;
  for (i = 0; i < 3; i++) v[2 + i] = fx_cm0[i];
  for (i = 0; i < 6; i++) v[5 + i] = fx_j0[i];
}

/* Checks a result against expected (tx, ty, cm, J), tilt about ref. */
static void check_result(const bt_eval_result *r, const double v[BT_PQ_COUNT], uint32_t ref) {
  double n = sqrt(v[0] * v[0] + v[1] * v[1] + 1.0), m[3] = {v[0] / n, v[1] / n, 1.0 / n};
  double u[3], w[3], J[3][3], tr;
  int i, j;
  fx_frame(ref, NB, u, w);
  for (i = 0; i < 3; i++) {
    assert_near(r->cm_m[i], v[2 + i], 1e-7);
    assert_near(r->mpa[i], m[i], 2e-8);
  }
  J[0][0] = v[5];
  J[1][1] = v[6];
  J[2][2] = v[7];
  J[0][1] = J[1][0] = v[8];
  J[0][2] = J[2][0] = v[9];
  J[1][2] = J[2][1] = v[10];
  for (i = 0; i < 3; i++)
    for (j = 0; j < 3; j++) assert_rel_near(r->inertia[i][j], J[i][j], 2e-7, 1000.0);
  assert_near(r->phi1_deg, atan2(m[0] * u[0] + m[1] * u[1], m[2]) * 57.295779513082320876798, 2e-6);
  assert_near(r->phi2_deg, atan2(m[0] * w[0] + m[1] * w[1], m[2]) * 57.295779513082320876798, 2e-6);
  /* principal moments: descending, sum = trace; the frame about the MPA */
  tr = r->principal_moments[0] + r->principal_moments[1] + r->principal_moments[2];
  assert_rel_near(tr, r->inertia[0][0] + r->inertia[1][1] + r->inertia[2][2], 1e-12, 1.0);
  (void)fc_check_result(r);
}

static void intact(void **state) {
  bt_state s;
  bt_eval_result r;
  double v[BT_PQ_COUNT];
  uint32_t ref;
  (void)state;
  intact_expect(v);
  for (ref = 0; ref < NB; ref++) {
    bt_state_init(&s, NB);
    s.ref_boom = ref;
    assert_int_equal(bt_eval(&tab, &s, &r), BT_OK);
    assert_int_equal(r.n_shortened, 0);
    check_result(&r, v, ref);
  }
}

static void one_boom(void **state) {
  static const double fr[] = {0.0, 0.01, 0.13, 0.5, 0.77, 0.999, 1.0 - 1e-12};
  bt_state s;
  bt_eval_result r;
  double v[BT_PQ_COUNT];
  uint32_t b, i;
  int m;
  (void)state;
  for (b = 0; b < NB; b++)
    for (m = 0; m < BT_MODE_COUNT; m++)
      for (i = 0; i < sizeof fr / sizeof fr[0]; i++) {
        bt_state_init(&s, NB);
        s.ref_boom = b;
        s.boom[b].fraction = fr[i];
        s.boom[b].mode = m;
        assert_int_equal(bt_eval(&tab, &s, &r), BT_OK);
        assert_int_equal(r.n_shortened, 1);
        expect_boom(b, m, fr[i] * FX_L, v);
        check_result(&r, v, b);
      }
}

static void two_booms_with_grid(void **state) {
  static const double fr[][2] = {{0.0, 0.0}, {0.3, 0.8}, {0.55, 0.1}, {0.999, 0.25}};
  bt_state s;
  bt_eval_result r;
  double vi[BT_PQ_COUNT], vj[BT_PQ_COUNT], v0[BT_PQ_COUNT], v[BT_PQ_COUNT];
  size_t i;
  int mj, q;
  (void)state;
  intact_expect(v0);
  for (mj = 0; mj < BT_MODE_COUNT; mj++)
    for (i = 0; i < sizeof fr / sizeof fr[0]; i++) {
      double xi = fr[i][0] * FX_L, xj = fr[i][1] * FX_L;
      bt_state_init(&s, NB);
      s.ref_boom = 2;
      s.boom[0].fraction = fr[i][0];
      s.boom[1].fraction = fr[i][1];
      s.boom[1].mode = mj;
      assert_int_equal(bt_eval(&tab, &s, &r), BT_OK);
      assert_int_equal(r.n_shortened, 2);
      expect_boom(0, BT_MODE_SEVERED, xi, vi);
      expect_boom(1, mj, xj, vj);
      for (q = 0; q < BT_PQ_COUNT; q++)
        v[q] = vi[q] + vj[q] - v0[q] + fx_pair_k(q, mj) * (FX_L - xi) * (FX_L - xj);
      check_result(&r, v, 2);
    }
}

static void unsupported_states(void **state) {
  bt_state s;
  bt_eval_result r;
  (void)state;
  bt_state_init(&s, NB);
  s.boom[0].fraction = 0.5;
  s.boom[2].fraction = 0.5; /* no grid for (0, 2) */
  assert_int_equal(bt_eval(&tab, &s, &r), BT_E_NO_PAIR_GRID);
  bt_state_init(&s, NB);
  s.boom[0].fraction = 0.5;
  s.boom[0].mode = BT_MODE_UNDEPLOYED; /* grid exists only for severed boom 0 */
  s.boom[1].fraction = 0.5;
  assert_int_equal(bt_eval(&tab, &s, &r), BT_E_NO_PAIR_GRID);
  s.boom[0].mode = BT_MODE_SEVERED;
  s.boom[3].fraction = 0.0;
  assert_int_equal(bt_eval(&tab, &s, &r), BT_E_UNSUPPORTED);
  s.boom[2].fraction = 0.9;
  assert_int_equal(bt_eval(&tab, &s, &r), BT_E_UNSUPPORTED);
}

static void input_errors(void **state) {
  static const double bad_nf[] = {NAN, INFINITY, -INFINITY};
  static const double bad_fr[] = {-1e-12, -0.5, 1.0 + 1e-12, 2.0};
  bt_state s;
  bt_eval_result r;
  bt_table empty;
  size_t i;
  double y, dy;
  (void)state;
  for (i = 0; i < 3; i++) {
    bt_state_init(&s, NB);
    s.boom[2].fraction = bad_nf[i];
    assert_int_equal(bt_eval(&tab, &s, &r), BT_E_INPUT_NONFINITE);
  }
  for (i = 0; i < 4; i++) {
    bt_state_init(&s, NB);
    s.boom[1].fraction = bad_fr[i];
    assert_int_equal(bt_eval(&tab, &s, &r), BT_E_FRACTION);
  }
  bt_state_init(&s, NB);
  s.ref_boom = NB;
  assert_int_equal(bt_eval(&tab, &s, &r), BT_E_BOOM_INDEX);
  bt_state_init(&s, NB - 1);
  assert_int_equal(bt_eval(&tab, &s, &r), BT_E_BOOM_COUNT);
  bt_state_init(&s, BT_MAX_BOOMS + 1);
  assert_int_equal(bt_eval(&tab, &s, &r), BT_E_BOOM_COUNT);
  bt_state_init(&s, NB);
  s.boom[3].mode = 2;
  assert_int_equal(bt_eval(&tab, &s, &r), BT_E_MODE);
  s.boom[3].mode = -1;
  assert_int_equal(bt_eval(&tab, &s, &r), BT_E_MODE);
  bt_state_init(&s, NB);
  assert_int_equal(bt_eval(NULL, &s, &r), BT_E_NULL);
  assert_int_equal(bt_eval(&tab, NULL, &r), BT_E_NULL);
  assert_int_equal(bt_eval(&tab, &s, NULL), BT_E_NULL);
  memset(&empty, 0, sizeof empty);
  assert_int_equal(bt_eval(&empty, &s, &r), BT_E_NOT_LOADED);
  assert_int_equal(bt_curve_eval(&tab, NB, 0, 0, 1.0, &y, &dy), BT_E_BOOM_INDEX);
  assert_int_equal(bt_curve_eval(&tab, 0, 2, 0, 1.0, &y, &dy), BT_E_MODE);
  assert_int_equal(bt_curve_eval(&tab, 0, 0, BT_Q_COUNT, 1.0, &y, &dy), BT_E_QUANTITY);
  assert_int_equal(bt_curve_eval(&tab, 0, 0, 0, NAN, &y, &dy), BT_E_INPUT_NONFINITE);
  assert_int_equal(bt_curve_eval(&empty, 0, 0, 0, 1.0, &y, &dy), BT_E_NOT_LOADED);
}

static void curve_eval_matches(void **state) {
  double y, dy, x;
  int q;
  (void)state;
  for (q = 0; q < BT_Q_COUNT; q++)
    for (x = 0.0; x <= FX_L; x += 0.37) {
      assert_int_equal(bt_curve_eval(&tab, 3, 1, q, x, &y, &dy), BT_OK);
      assert_rel_near(y, fx_value(3, NB, 1, q, x), 2e-7, 1e-3);
      /* slope error from float32 values: ~ 3 ulp(y) / h inside a segment */
      assert_near(dy, fx_deriv(3, 1, q, x), 2e-7 * fabs(y) + 2e-6 * fabs(dy));
    }
  /* outside [0, L]: clamped to the ends */
  assert_int_equal(bt_curve_eval(&tab, 0, 0, BT_Q_PHI, -5.0, &y, &dy), BT_OK);
  assert_rel_near(y, fx_value(0, NB, 0, BT_Q_PHI, 0.0), 1e-7, 1e-6);
  assert_int_equal(bt_curve_eval(&tab, 0, 0, BT_Q_PHI, FX_L + 3.0, &y, &dy), BT_OK);
  assert_near(y, 0.0, 0.0);
}

static void eigen_known(void **state) {
  double a[3][3] = {{2, 0, 0}, {0, 5, 0}, {0, 0, 3}}, w[3], v[3][3];
  double c = cos(0.3), s = sin(0.3);
  double rot[3][3], d[3] = {1900.0, 1300.0, 1300.0 + 1e-9};
  int i, j, k;
  (void)state;
  assert_int_equal(bt_eigen_sym3((const double(*)[3])a, w, v), BT_OK);
  assert_near(w[0], 5, 0);
  assert_near(w[1], 3, 0);
  assert_near(w[2], 2, 0);
  assert_near(v[1][0], 1, 0);
  assert_near(v[2][1], 1, 0);
  assert_near(v[0][2], 1, 0);
  /* R diag(d) R^T with two nearly equal moments */
  rot[0][0] = c;
  rot[0][1] = -s;
  rot[0][2] = 0;
  rot[1][0] = s * 0.8;
  rot[1][1] = c * 0.8;
  rot[1][2] = -0.6;
  rot[2][0] = s * 0.6;
  rot[2][1] = c * 0.6;
  rot[2][2] = 0.8;
  for (i = 0; i < 3; i++)
    for (j = 0; j < 3; j++) {
      a[i][j] = 0;
      for (k = 0; k < 3; k++) a[i][j] += rot[i][k] * d[k] * rot[j][k];
    }
  assert_int_equal(bt_eigen_sym3((const double(*)[3])a, w, v), BT_OK);
  assert_rel_near(w[0], 1900.0, 1e-14, 1.0);
  assert_rel_near(w[1], 1300.0, 1e-12, 1.0);
  assert_rel_near(w[2], 1300.0, 1e-12, 1.0);
  for (i = 0; i < 3; i++) assert_near(fabs(v[i][0]), fabs(rot[i][0]), 1e-12);
  memset(a, 0, sizeof a);
  assert_int_equal(bt_eigen_sym3((const double(*)[3])a, w, v), BT_OK);
  assert_near(w[0], 0, 0);
  a[1][2] = NAN;
  assert_int_equal(bt_eigen_sym3((const double(*)[3])a, w, v), BT_E_INPUT_NONFINITE);
  assert_int_equal(bt_eigen_sym3(NULL, w, v), BT_E_NULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(intact),
      cmocka_unit_test(one_boom),
      cmocka_unit_test(two_booms_with_grid),
      cmocka_unit_test(unsupported_states),
      cmocka_unit_test(input_errors),
      cmocka_unit_test(curve_eval_matches),
      cmocka_unit_test(eigen_known),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
