// The boomtab.att/1 reader (gen/attitude/att_file, iso_time): every rule of
// formats README sec. 7 refused with the file, the line and the column
// named; the allowed liberties (sign flips, near-unit quaternions, columns
// in any order, comments, ISO 8601 or seconds) accepted; the writer's text
// read back to the same samples.
// C++ headers first: cmocka's macros (fail, ...) clash with libstdc++.
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "attitude/att_file.hpp"
#include "attitude/iso_time.hpp"
#include "model/spacecraft.hpp"

#include "bt_test.h"

using namespace boomtab;
using namespace boomtab::att;

namespace {

// n rows of a slow rotation about +Z, header `cols` (q columns given as
// "q"), each row from `row(k)`.
std::string rows_text(int n, double dt = 1.0) {
  std::string s = "# a comment line\ntime,q_w,q_x,q_y,q_z\n";
  for (int k = 0; k < n; ++k) {
    const double a = 0.05 * k;
    char b[160];
    std::snprintf(b, sizeof b, "%.3f,%.12f,0,0,%.12f\n", k * dt, std::cos(a), std::sin(a));
    s += b;
  }
  return s;
}

// The message of the InputError `text` raises ("" if none).
std::string error_of(const std::string& text, const AttReadOptions& o = {}) {
  try {
    read_att_text(text, "t.csv", o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& s, const std::string& part) {
  if (s.find(part) != std::string::npos) return true;
  print_message("message lacks \"%s\": %s\n", part.c_str(), s.c_str());
  return false;
}

// Replaces line `line` (1-based) of `text`.
std::string with_line(const std::string& text, int line, const std::string& repl) {
  size_t pos = 0;
  for (int k = 1; k < line; ++k) pos = text.find('\n', pos) + 1;
  const size_t end = text.find('\n', pos);
  return text.substr(0, pos) + repl + text.substr(end);
}

}  // namespace

static void reads_good_file(void** state) {
  (void)state;
  const AttData d = read_att_text(rows_text(20), "t.csv");
  assert_int_equal(d.size(), 20);
  assert_false(d.iso_time);
  assert_near(d.t[3] - d.t[2], 1.0, 1e-12);
  assert_int_equal(d.line[0], 3);  // comment and header first
  assert_near(d.q[5].z(), std::sin(0.25), 1e-12);
  assert_int_equal(d.sign_flips, 0);
}

static void columns_any_order_optional_columns(void** state) {
  (void)state;
  std::string s = "q_z,fuel_fraction,q_y,w_x,w_y,w_z,sigma_arcsec,q_x,time,q_w\n";
  for (int k = 0; k < 12; ++k)
    s +=
        "0," + std::string(k == 3 ? "" : "0.4") + ",0,0.1,0,0.2,12,0," + std::to_string(k) + ",1\n";
  const AttData d = read_att_text(s, "t.csv");
  assert_true(d.has_fuel && d.has_gyro && d.has_sigma);
  assert_near(d.fuel[0], 0.4, 1e-15);
  assert_true(std::isnan(d.fuel[3]));  // an empty optional field
  assert_near(d.w[2].z(), 0.2, 1e-15);
  assert_near(d.sigma_arcsec[7], 12, 1e-15);
}

static void sign_flips_and_normalisation(void** state) {
  (void)state;
  std::string s = rows_text(12);
  char flipped[128];
  std::snprintf(flipped, sizeof flipped, "3.000,%.12f,0,0,%.12f", -std::cos(0.15), -std::sin(0.15));
  s = with_line(s, 6, flipped);
  // 5e-7 off unit length: normalised, counted.
  s = with_line(s, 8, "5.000,1.0000005,0,0,0");
  const AttData d = read_att_text(s, "t.csv");
  assert_int_equal(d.sign_flips, 2);  // into the flipped row and out of it
  assert_int_equal(d.normalised, 1);
  assert_near(d.q[5].norm(), 1.0, 1e-15);
}

static void iso_times(void** state) {
  (void)state;
  double s = 0;
  std::string why;
  assert_true(parse_iso8601("2026-03-01T12:00:00.250Z", &s, &why));
  assert_near(s, 1772366400.25, 1e-6);
  assert_true(parse_iso8601("2026-03-01T13:00:00.250+01:00", &s, &why));
  assert_near(s, 1772366400.25, 1e-6);
  assert_false(parse_iso8601("2026-03-01T12:00:00", &s, &why));   // no zone: refused
  assert_false(parse_iso8601("2026-02-29T12:00:00Z", &s, &why));  // not a leap year
  assert_true(parse_iso8601("2028-02-29T12:00:00Z", &s, &why));
  // A leap second is refused with its reason, not read as the next day's first second.
  assert_false(parse_iso8601("2016-12-31T23:59:60.500Z", &s, &why));
  assert_non_null(strstr(why.c_str(), "leap second"));
  assert_false(parse_iso8601("2016-12-31T12:00:60Z", &s, &why));
  assert_non_null(strstr(why.c_str(), "out of range"));
  assert_string_equal(format_iso8601(1772366400.25).c_str(), "2026-03-01T12:00:00.250000Z");
  std::string t = "time,q_w,q_x,q_y,q_z\n";
  for (int k = 0; k < 12; ++k)
    t += "2026-03-01T12:00:0" + std::to_string(k % 10) + (k < 10 ? "" : ".5") + "Z,1,0,0,0\n";
  // k = 10, 11 go back to :00.5 and :01.5: not increasing.
  const std::string e = error_of(t);
  assert_true(has(e, "t.csv:12:") && has(e, "strictly increasing"));
}

static void every_rule_named(void** state) {
  (void)state;
  const std::string good = rows_text(15);
  struct Case {
    int line;
    std::string row, want;
  } cases[] = {
      {5, "2.000,0.9,0,0,0.1", "norm"},    {5, "2.000,1,0,0", "fields"},
      {5, "2.000,x1,0,0,0", "column q_w"}, {5, "2.000,1,0,,0", "column q_y: empty field"},
      {5, "2.000,1,0,inf,0", "finite"},    {6, "2.000,1,0,0,0", "strictly increasing"},
      {5, "nan,1,0,0,0", "column time"},
  };
  for (const auto& c : cases) {
    const std::string e = error_of(with_line(good, c.line, c.row));
    assert_true(has(e, "t.csv:" + std::to_string(c.line) + ":"));
    assert_true(has(e, c.want));
  }
  // Header rules.
  assert_true(has(error_of("time,q_w,q_x,q_y\n0,1,0,0\n"), "required column \"q_z\""));
  assert_true(has(error_of("time,q_w,q_x,q_y,q_z,q_w\n"), "duplicate column"));
  assert_true(has(error_of("time,q_w,q_x,q_y,q_z,speed\n"), "unknown column \"speed\""));
  assert_true(has(error_of("time,q_w,q_x,q_y,q_z,w_x\n"), "gyro columns"));
  assert_true(has(error_of("# only a comment\n"), "no header"));
  std::string s = "time,q_w,q_x,q_y,q_z,fuel_fraction,sigma_arcsec\n";
  for (int k = 0; k < 12; ++k) s += std::to_string(k) + ",1,0,0,0,0.5,10\n";
  assert_true(
      has(error_of(with_line(s, 4, "2,1,0,0,0,1.5,10")), "fuel_fraction: must be in [0, 1]"));
  assert_true(has(error_of(with_line(s, 4, "2,1,0,0,0,0.5,-1")), "sigma_arcsec: must be > 0"));
  // Too few rows.
  assert_true(has(error_of(rows_text(5)), "at least 10"));
}

static void bad_rows_all_reported_or_skipped(void** state) {
  (void)state;
  std::string s = rows_text(40);
  s = with_line(s, 7, "4.000,2,0,0,0");
  s = with_line(s, 20, "17.000,1,0,0,zz");
  const std::string e = error_of(s);
  assert_true(has(e, "2 bad row(s)") && has(e, "t.csv:7:") && has(e, "t.csv:20:"));
  AttReadOptions o;
  o.skip_bad_rows = true;
  const AttData d = read_att_text(s, "t.csv", o);
  assert_int_equal(d.size(), 38);
  assert_int_equal(d.dropped.size(), 2);
  assert_true(has(d.dropped[1], "t.csv:20:"));
}

static void writer_round_trip(void** state) {
  (void)state;
  std::vector<AttRow> rows;
  for (int k = 0; k < 15; ++k) {
    AttRow r;
    r.t = 0.25 * k;
    r.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d(0.1, 0.2, 1).normalized()));
    r.w = Eigen::Vector3d(1e-4, -2e-4, 0.3);
    r.fuel = 0.3;
    rows.push_back(r);
  }
  AttWriteOptions w;
  w.iso_time = true;
  w.epoch = 1772366400;
  w.gyro = w.fuel = true;
  const AttData d = read_att_text(write_att_text(rows, w), "rt.csv");
  assert_true(d.iso_time && d.has_gyro && d.has_fuel && !d.has_sigma);
  assert_near(d.epoch, 1772366400, 1e-6);
  for (int k = 0; k < 15; ++k) {
    assert_near(d.t[k], 0.25 * k, 1e-6);
    assert_near(d.q[k].angularDistance(rows[k].q), 0, 1e-11);
    assert_near(d.w[k].y(), -2e-4, 1e-14);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(reads_good_file),
      cmocka_unit_test(columns_any_order_optional_columns),
      cmocka_unit_test(sign_flips_and_normalisation),
      cmocka_unit_test(iso_times),
      cmocka_unit_test(every_rule_named),
      cmocka_unit_test(bad_rows_all_reported_or_skipped),
      cmocka_unit_test(writer_round_trip),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
