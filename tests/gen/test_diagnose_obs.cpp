// boomtab.obs/1 reader: every rule of formats README sec. 4 is enforced with
// the file name, the line and the rule in the message; --skip-bad-rows drops
// and reports. Also the tangent-plane residual and the effect arguments.
// C++ headers first: cmocka's macros (fail, ...) clash with libstdc++.
#include <string>

#include "diagnose/synth.hpp"

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
extern "C" {  // cmocka 1.1.5 declares print_error without C linkage
#include <cmocka.h>
}

#include "bt_test.h"

using namespace boomtab;
using namespace boomtab::diag;

static const std::string kDir = "tests/gen/data/";

// Reading `file` fails and the message holds every one of `parts`.
static void expect_error(const char* file, std::initializer_list<const char*> parts,
                         bool skip = false) {
  ReadOptions ro;
  ro.skip_bad_rows = skip;
  try {
    read_obs_file(kDir + file, 4, ro);
  } catch (const InputError& e) {
    const std::string m = e.what();
    for (const char* p : parts) {
      if (m.find(p) == std::string::npos) {
        print_error("message \"%s\" lacks \"%s\"\n", m.c_str(), p);
        fail();
      }
    }
    return;
  }
  print_error("%s was accepted\n", file);
  fail();
}

static void good_file(void** state) {
  (void)state;
  const ObsSet s = read_obs_file(kDir + "obs_good.csv", 4);
  assert_int_equal(s.rows.size(), 3);
  assert_string_equal(s.rows[1].id.c_str(), "b");
  assert_int_equal(s.rows[1].line, 4);  // comment and header lines count
  assert_near(s.rows[1].state.f[1], 0.5, 0);
  assert_int_equal(s.rows[1].state.undeployed.size(), 1);
  assert_int_equal(s.rows[1].state.undeployed[0], 1);
  assert_near(s.rows[2].sigma_deg, 0.002, 0);
  assert_near(s.rows[2].mpa.norm(), 1.0, 1e-15);
}

static void missing_column(void** state) {
  (void)state;
  expect_error("obs_missing_column.csv", {"obs_missing_column.csv:1:", "mpa_z", "missing"});
}
static void nan_value(void** state) {
  (void)state;
  // line 3, column 18: where "nan" starts in the data file
  expect_error("obs_nan.csv", {"obs_nan.csv:3:18:", "mpa_x", "finite"});
}
static void byte_order_mark(void** state) {
  (void)state;
  const ObsSet s = read_obs_file(kDir + "obs_bom.csv", 4);
  assert_int_equal(s.rows.size(), 1);
  assert_string_equal(s.rows[0].id.c_str(), "a");
}
static void subnormal_numbers(void** state) {
  (void)state;
  const ObsSet s = read_obs_file(kDir + "obs_subnormal.csv", 4);
  assert_int_equal(s.rows.size(), 2);
  assert_true(s.rows[0].mpa.x() > 0 && s.rows[0].mpa.x() < 1e-300);
}
static void overflow_number(void** state) {
  (void)state;
  expect_error("obs_overflow.csv", {"obs_overflow.csv:3:15:", "mpa_x", "1e400", "range"});
}
static void huge_boom_column(void** state) {
  (void)state;
  expect_error("obs_big_boom_column.csv",
               {"obs_big_boom_column.csv:1:", "f99999999999999999999", "boom count mismatch"});
}
static void bad_utf8_id(void** state) {
  (void)state;
  expect_error("obs_bad_utf8.csv", {"obs_bad_utf8.csv:2:1:", "id", "UTF-8"});
}
static void not_a_file(void** state) {
  (void)state;
  expect_error("", {"tests/gen/data/", "regular file"});  // the directory itself
}
static void spacecraft_hash_line(void** state) {
  (void)state;
  const ObsSet s = read_obs_file(kDir + "obs_hash.csv", 4);
  assert_true(s.declares_hash);
  assert_true(s.declared_hash == 0x0123456789abcdefULL);
  assert_int_equal(s.hash_line, 1);
  ReadOptions ro;
  ro.check_hash = true;
  ro.expect_hash = 0x0123456789abcdefULL;
  assert_int_equal(read_obs_file(kDir + "obs_hash.csv", 4, ro).rows.size(), 1);
  ro.expect_hash = 0xfeedULL;
  ro.expect_name = "other-craft";
  bool threw = false;
  try {
    read_obs_file(kDir + "obs_hash.csv", 4, ro);
  } catch (const InputError& e) {
    const std::string m = e.what();
    threw = m.find("obs_hash.csv:1:") != std::string::npos &&
            m.find("0x0123456789abcdef") != std::string::npos &&
            m.find("other-craft, 0x000000000000feed") != std::string::npos;
    if (!threw) print_error("message: %s\n", m.c_str());
  }
  assert_true(threw);
  expect_error("obs_hash_bad.csv", {"obs_hash_bad.csv:1:", "0xnothex", "hexadecimal"});
  expect_error("obs_hash_twice.csv", {"obs_hash_twice.csv:2:", "second time", "line 1"});
  assert_string_equal(hash_comment(0xabcULL).c_str(), "spacecraft_hash: 0x0000000000000abc");
}
static void iso_time(void** state) {
  (void)state;
  const ObsSet s = read_obs_file(kDir + "obs_time_iso.csv", 4);
  assert_true(s.time_iso);
  // 2026-03-01T12:00:00Z is 1772366400 s after the epoch (Python's datetime)
  assert_near(s.rows[0].t, 1772366400.0, 0);
  assert_near(s.rows[1].t, 1772366400.0 + 1800, 0);  // 14:30 at +02:00 is 12:30 UTC
  assert_near(s.rows[2].t, 1772366400.0 + 9000.5, 0);
  expect_error("obs_time_bad.csv", {"3 bad row(s)", "obs_time_bad.csv:3:27:", "mixes",
                                    "obs_time_bad.csv:4:27:", "neither a number nor ISO 8601",
                                    "obs_time_bad.csv:5:27:", "earlier than"});
}
static void non_unit(void** state) {
  (void)state;
  expect_error("obs_nonunit.csv", {"obs_nonunit.csv:3:", "unit vector", "1e-6"});
}
static void duplicate_id(void** state) {
  (void)state;
  expect_error("obs_duplicate_id.csv", {"obs_duplicate_id.csv:4:", "duplicate id", "line 2"});
}
static void boom_count(void** state) {
  (void)state;
  expect_error("obs_boom_count.csv", {"obs_boom_count.csv:1:", "f4", "boom count mismatch"});
  expect_error("obs_boom_count_extra.csv",
               {"obs_boom_count_extra.csv:1:", "f5", "boom count mismatch"});
}
static void sigma_not_positive(void** state) {
  (void)state;
  expect_error("obs_sigma_zero.csv", {"obs_sigma_zero.csv:4:", "sigma_deg", "> 0"});
  expect_error("obs_sigma_negative.csv", {"obs_sigma_negative.csv:4:", "sigma_deg", "> 0"});
}
static void fraction_out_of_range(void** state) {
  (void)state;
  expect_error("obs_fraction_range.csv", {"obs_fraction_range.csv:3:", "f2", "[0, 1]"});
  expect_error("obs_fuel_range.csv", {"obs_fuel_range.csv:3:", "fuel_fraction", "[0, 1]"});
}
static void every_bad_row_reported(void** state) {
  (void)state;
  expect_error("obs_two_bad.csv",
               {"2 bad row(s)", "obs_two_bad.csv:3:", "obs_two_bad.csv:5:", "--skip-bad-rows"});
}
static void skip_bad_rows(void** state) {
  (void)state;
  ReadOptions ro;
  ro.skip_bad_rows = true;
  const ObsSet s = read_obs_file(kDir + "obs_two_bad.csv", 4, ro);
  assert_int_equal(s.rows.size(), 3);
  assert_int_equal(s.dropped.size(), 2);
  assert_true(s.dropped[0].find("obs_two_bad.csv:3:") != std::string::npos);
  assert_true(s.dropped[1].find("obs_two_bad.csv:5:") != std::string::npos);
  // A header problem is never skipped: the file as a whole is wrong.
  expect_error("obs_missing_column.csv", {"missing"}, true);
}
static void write_read_round_trip(void** state) {
  (void)state;
  const Spacecraft sc = default_spacecraft();
  std::mt19937_64 rng(3);
  std::vector<ObsRow> rows = random_rows(sc, 12, StateDraw{}, rng);
  synth_rows(sc, {}, rows, 0.001, rng);
  const ObsSet s = read_obs_text(write_obs_text(rows, 4), "mem.csv", 4);
  assert_int_equal(s.rows.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    assert_near((s.rows[i].mpa - rows[i].mpa).norm(), 0, 1e-15);
    assert_near(s.rows[i].state.fuel, rows[i].state.fuel, 0);
    assert_int_equal(s.rows[i].state.undeployed.size(), rows[i].state.undeployed.size());
  }
  ReadOptions st;
  st.require_mpa = false;  // a state file for synth --states
  assert_int_equal(read_obs_text(write_obs_text(rows, 4, {}, false), "s.csv", 4, st).rows.size(),
                   rows.size());
}
static void tangent_plane(void** state) {
  (void)state;
  const Vector3d m = Vector3d(0.02, -0.01, 1).normalized();
  const Vector3d o = tangent_offset(m, 1e-4, -3e-5);
  const Vector2d r = tangent_residual(m, o);
  assert_near(r.x(), 1e-4, 1e-15);
  assert_near(r.y(), -3e-5, 1e-15);
  assert_near(tangent_residual(m, -o).x(), 1e-4, 1e-15);  // axes are unsigned
}
static void effect_arguments(void** state) {
  (void)state;
  const Spacecraft sc = default_spacecraft();
  auto e = effects_from_args(sc, {"fuel_asymmetry"}, {"d1=0.02", "d2=-0.01", "d3=0.01"});
  assert_near(e[0].params[3], -0.02, 1e-15);  // dK = -sum
  bool threw = false;
  try {
    effects_from_args(sc, {"boom_density_scale", "tip_mass_scale"}, {"s=0.1"});
  } catch (const InputError&) {
    threw = true;  // ambiguous: write boom_density_scale.s=...
  }
  assert_true(threw);
  e = effects_from_args(sc, {"boom_density_scale", "tip_mass_scale"},
                        {"boom_density_scale.s=0.1", "tip_mass_scale.s=-0.2"});
  assert_near(e[1].params[0], -0.2, 0);
  threw = false;
  try {
    effects_from_args(sc, {"body_cm_offset"}, {"dx=0.001"});
  } catch (const InputError&) {
    threw = true;  // dy missing
  }
  assert_true(threw);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(good_file),
      cmocka_unit_test(missing_column),
      cmocka_unit_test(nan_value),
      cmocka_unit_test(byte_order_mark),
      cmocka_unit_test(subnormal_numbers),
      cmocka_unit_test(overflow_number),
      cmocka_unit_test(huge_boom_column),
      cmocka_unit_test(bad_utf8_id),
      cmocka_unit_test(not_a_file),
      cmocka_unit_test(spacecraft_hash_line),
      cmocka_unit_test(iso_time),
      cmocka_unit_test(non_unit),
      cmocka_unit_test(duplicate_id),
      cmocka_unit_test(boom_count),
      cmocka_unit_test(sigma_not_positive),
      cmocka_unit_test(fraction_out_of_range),
      cmocka_unit_test(every_bad_row_reported),
      cmocka_unit_test(skip_bad_rows),
      cmocka_unit_test(write_read_round_trip),
      cmocka_unit_test(tangent_plane),
      cmocka_unit_test(effect_arguments),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
