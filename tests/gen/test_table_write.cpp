// Table writer against the C loader: images it writes load, evaluate to the
// curves they were given, round monotone curves so that the loader's rules
// hold exactly, stay within the size goal, are deterministic, and invalid
// images are refused with the field named.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "boomtab.h"
#include "tables/table_write.hpp"

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
extern "C" {  // cmocka 1.1.5 declares print_error without C linkage
#include <cmocka.h>
}

#include "bt_test.h"

using namespace boomtab;

// Curves in w = L - X: q = I + a w + b w^2 (+ c w^3 for free curves).
static HermiteCurve poly(const std::vector<double>& x, double L, double I, double a, double b,
                         double c, int mono) {
  HermiteCurve h;
  h.monotone = mono;
  for (double xk : x) {
    const double w = L - xk;
    h.y.push_back(I + w * (a + w * (b + w * c)));
    h.dy.push_back(-(a + w * (2 * b + w * 3 * c)));
  }
  return h;
}

static TableImage image(int n_booms, int n_knots, bool pair) {
  TableImage img;
  img.spacecraft_name = "writer-test";
  img.spacecraft_hash = 0xFEEDFACECAFEBEEFull;
  img.fuel_fraction = 0.3;
  img.generator_version = "test 1";
  img.budget = {1e-4, 1e-6, 1e-7, pair ? 1e-4 : 0.0, 100};
  img.intact_cm_m = {0.005, 0.002, 0.7};
  img.intact_inertia = {1200, 1300, 1900, -2, 3, -1.5};
  img.intact_tilt = {0, 0};
  img.total_mass_kg = 1360;
  for (int b = 0; b < n_booms; b++) {
    BoomSection s;
    s.length_m = 60.0;
    const double th = (-30.0 + 90.0 * b) * M_PI / 180.0;
    s.attachment_m = {1.597 * std::cos(th), 1.597 * std::sin(th), 1.051};
    s.part_ends_m = {57.0, 57.071, 58.821, 58.9};
    s.length_m = 58.9;
    for (int k = 0; k < n_knots; k++)
      s.knots_m.push_back(s.length_m * std::pow(double(k) / (n_knots - 1), 0.7));
    s.knots_m.back() = s.length_m;
    for (int m = 0; m < TM_COUNT; m++) {
      auto& q = s.mode[m].q;
      const double L = s.length_m;
      q[TQ_TAU1] = poly(s.knots_m, L, 0, 4e-4, 1e-6, 0, -1);
      q[TQ_TAU2] = poly(s.knots_m, L, 0, 1e-4, 3e-7, 0, -1);
      q[TQ_PHI] = poly(s.knots_m, L, 0, 4e-4, 1.2e-6, 0, -1);
      for (int i = 0; i < 3; i++)
        q[TQ_CMX + i] = poly(s.knots_m, L, img.intact_cm_m[i], 1e-5, 1e-8, 1e-10, 0);
      for (int i = 0; i < 6; i++)
        q[TQ_JXX + i] = poly(s.knots_m, L, img.intact_inertia[i], -0.3, -0.01, 1e-5, 0);
    }
    img.booms.push_back(s);
  }
  if (pair) {
    PairGrid g;
    g.boom_i = 0;
    g.boom_j = 1;
    g.xi_m = {0, 20, 40, 58.9};
    g.xj_m = {0, 30, 58.9};
    for (int q = 0; q < PQ_COUNT; q++)  // distinct values, so the layout shows
      for (int i = 0; i < 4 * 4 * 3; i++) g.d[q].push_back(1e-6 * (1 + q + 0.01 * i));
    img.pairs.push_back(g);
  }
  return img;
}

static void round_trip(void**) {
  const TableImage img = image(4, 12, true);
  const std::vector<uint8_t> bytes = table_bytes(img);
  bt_table t;
  assert_int_equal(bt_table_load(&t, bytes.data(), bytes.size()), BT_OK);
  assert_int_equal(t.boom_count, 4);
  assert_int_equal(t.pair_count, 1);
  assert_string_equal(t.spacecraft_name, "writer-test");
  assert_true(t.spacecraft_hash == img.spacecraft_hash);
  for (unsigned b = 0; b < 4; b++)
    for (int m = 0; m < 2; m++)
      for (int q = 0; q < TQ_COUNT; q++)
        for (std::size_t k = 0; k < img.booms[b].knots_m.size(); k++) {
          double y, dy;
          const HermiteCurve& c = img.booms[b].mode[m].q[q];
          assert_int_equal(bt_curve_eval(&t, b, m, q, img.booms[b].knots_m[k], &y, &dy), BT_OK);
          assert_rel_near(y, c.y[k], 1e-7, 1e-9);
          assert_rel_near(dy, c.dy[k], 1e-6, 1e-9);
        }
  // The pair grid where FORMAT.md sec. 4 puts it: node (a, b) of quantity q
  // at 16 ((q n_i + a) n_j + b) after the nodes, value first.
  const bt_pair_view& pv = t.pair[0];
  assert_int_equal(pv.d_offset, pv.section_offset + 24 + 8 * (4 + 3));
  for (int q = 0; q < PQ_COUNT; q++)
    for (int a = 0; a < 4; a++)
      for (int nb = 0; nb < 3; nb++)
        for (int c = 0; c < 4; c++) {
          float f;
          std::memcpy(&f, bytes.data() + pv.d_offset + 16 * ((q * 4 + a) * 3 + nb) + 4 * c, 4);
          assert_true(f == float(img.pairs[0].d[q][4 * (a * 3 + nb) + c]));
        }
  assert_true(table_bytes(img) == bytes);  // deterministic
}

static void size_goal(void**) {
  const TableImage img = image(4, 19, false);
  const std::vector<uint8_t> bytes = table_bytes(img);
  bt_table t;
  assert_int_equal(bt_table_load(&t, bytes.data(), bytes.size()), BT_OK);
  std::size_t single = 0;
  for (unsigned b = 0; b < 4; b++) single += t.boom[b].section_bytes;
  assert_true(single <= 16384);
  assert_int_equal(single, 4 * boom_section_bytes(19, 4));
}

// Slopes at exactly 3x the secant and values that collapse under float32
// rounding: the writer must repair both so the loader accepts the table.
static void monotone_rounding(void**) {
  TableImage img = image(1, 6, false);
  HermiteCurve& c = img.booms[0].mode[0].q[TQ_TAU1];
  const auto& x = img.booms[0].knots_m;
  // y[1] -> y[2] falls by far less than a float32 ulp: flat once rounded.
  c.y = {1e-3, 8e-4, 8e-4 - 1e-13, 3e-4, 1e-4, 0};
  c.dy.assign(6, 0);
  for (int k = 0; k < 6; k++) {  // slopes just beyond the FC bound, within slack
    double b = 1e300;
    if (k + 1 < 6) b = std::min(b, 3.0 * std::fabs((c.y[k + 1] - c.y[k]) / (x[k + 1] - x[k])));
    if (k > 0) b = std::min(b, 3.0 * std::fabs((c.y[k] - c.y[k - 1]) / (x[k] - x[k - 1])));
    c.dy[k] = -b * (1 + 1e-7);
  }
  const std::vector<uint8_t> bytes = table_bytes(img);
  bt_table t;
  assert_int_equal(bt_table_load(&t, bytes.data(), bytes.size()), BT_OK);
  // PHI with a tiny negative end value is stored as exactly 0.
  img.booms[0].mode[1].q[TQ_PHI].y.back() = -1e-12;
  const std::vector<uint8_t> b2 = table_bytes(img);
  assert_int_equal(bt_table_load(&t, b2.data(), b2.size()), BT_OK);
}

static void expect_refused(const TableImage& img, const std::string& field) {
  try {
    (void)table_bytes(img);
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).find(field) == std::string::npos) {
      print_error("message '%s' does not name '%s'\n", e.what(), field.c_str());
      fail();
    }
    return;
  }
  print_error("image with bad %s was accepted\n", field.c_str());
  fail();
}

static void invalid_images(void**) {
  const TableImage good = image(2, 5, true);
  TableImage img = good;
  img.booms[1].knots_m[2] = img.booms[1].knots_m[1];
  expect_refused(img, "booms[1].knots_m[2]");
  img = good;
  img.booms[0].knots_m.back() = 58.0;
  expect_refused(img, "booms[0].knots_m[4]");
  img = good;
  img.booms[0].mode[1].q[TQ_PHI].y[2] += 1.0;
  expect_refused(img, "booms[0].undeployed.PHI.y[2]");
  img = good;
  img.booms[0].mode[0].q[TQ_TAU2].dy[1] = 1.0;
  expect_refused(img, "booms[0].severed.TAU2.dy[1]");
  img = good;
  img.booms[1].mode[0].q[TQ_JXY].y[3] = NAN;
  expect_refused(img, "booms[1].severed.JXY.y[3]");
  img = good;
  img.booms[1].mode[0].q[TQ_CMX].dy[0] = 1e39;
  expect_refused(img, "booms[1].severed.CMX.dy[0]");
  img = good;
  img.booms[0].mode[0].q[TQ_PHI].monotone = 0;
  expect_refused(img, "booms[0].severed.PHI.monotone");
  img = good;
  img.booms[0].mode[0].q[TQ_PHI].y.back() = 1e-3;
  expect_refused(img, "booms[0].severed.PHI.y[4]");
  img = good;
  img.fuel_fraction = 1.2;
  expect_refused(img, "fuel_fraction");
  img = good;
  img.spacecraft_name = std::string(64, 'x');
  expect_refused(img, "spacecraft_name");
  img = good;
  img.pairs.push_back(img.pairs[0]);
  expect_refused(img, "pairs[1]");
  img = good;
  img.pairs[0].d[3].pop_back();
  expect_refused(img, "pairs[0].d[3]");
  img = good;
  img.booms.clear();
  expect_refused(img, "booms");
  img = good;
  img.booms[0].attachment_m = {0, 0, 1};
  expect_refused(img, "booms[0].attachment_m");
}

static void c_source(void**) {
  const std::vector<uint8_t> bytes = {0x42, 0x54, 0x41, 0x42, 0x00, 0xff};
  const std::string s = table_c_source(bytes, "mms_fuel30");
  assert_true(s.find("const unsigned char mms_fuel30[6] = {") != std::string::npos);
  assert_true(s.find("0x42, 0x54, 0x41, 0x42, 0x00, 0xff\n};") != std::string::npos);
  assert_true(s.find("const unsigned long mms_fuel30_len = 6ul;") != std::string::npos);
  bool threw = false;
  try {
    (void)table_c_source(bytes, "9bad");
  } catch (const std::invalid_argument&) {
    threw = true;
  }
  assert_true(threw);
  threw = false;
  try {
    (void)table_c_source({}, "ok");
  } catch (const std::invalid_argument&) {
    threw = true;
  }
  assert_true(threw);
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(round_trip),        cmocka_unit_test(size_goal),
      cmocka_unit_test(monotone_rounding), cmocka_unit_test(invalid_images),
      cmocka_unit_test(c_source),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
