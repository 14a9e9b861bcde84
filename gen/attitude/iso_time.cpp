#include "attitude/iso_time.hpp"

#include <cmath>
#include <cstdio>

namespace boomtab::att {

namespace {

// Days from 1970-01-01 to y-m-d (proleptic Gregorian; H. Hinnant's algorithm).
long days_from_civil(long y, unsigned m, unsigned d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<long>(doe) - 719468;
}

void civil_from_days(long z, long* y, unsigned* m, unsigned* d) {
  z += 719468;
  const long era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  *d = doy - (153 * mp + 2) / 5 + 1;
  *m = mp < 10 ? mp + 3 : mp - 9;
  *y = static_cast<long>(yoe) + era * 400 + (*m <= 2);
}

bool is_leap(long y) {
  return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
}

unsigned days_in_month(long y, unsigned m) {
  static const unsigned k[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && is_leap(y) ? 29 : k[m - 1];
}

// Reads exactly n digits at s[*i].
bool digits(const std::string& s, size_t* i, int n, long* v) {
  long x = 0;
  for (int k = 0; k < n; ++k, ++*i) {
    if (*i >= s.size() || s[*i] < '0' || s[*i] > '9') return false;
    x = 10 * x + (s[*i] - '0');
  }
  *v = x;
  return true;
}

bool expect(const std::string& s, size_t* i, char c) {
  if (*i >= s.size() || s[*i] != c) return false;
  ++*i;
  return true;
}

}  // namespace

bool looks_like_iso8601(const std::string& s) {
  size_t i = 0;
  long v = 0;
  return digits(s, &i, 4, &v) && expect(s, &i, '-') && digits(s, &i, 2, &v) && expect(s, &i, '-') &&
         digits(s, &i, 2, &v);
}

bool parse_iso8601(const std::string& s, double* seconds, std::string* why) {
  size_t i = 0;
  long y, mo, d, h, mi, se;
  auto bad = [&](const char* rule) {
    *why = std::string("\"") + s + "\" is not an ISO 8601 UTC time (" + rule + ")";
    return false;
  };
  if (!(digits(s, &i, 4, &y) && expect(s, &i, '-') && digits(s, &i, 2, &mo) && expect(s, &i, '-') &&
        digits(s, &i, 2, &d)))
    return bad("expected YYYY-MM-DD");
  if (!(expect(s, &i, 'T') || expect(s, &i, 't'))) return bad("expected 'T' between date and time");
  if (!(digits(s, &i, 2, &h) && expect(s, &i, ':') && digits(s, &i, 2, &mi) && expect(s, &i, ':') &&
        digits(s, &i, 2, &se)))
    return bad("expected hh:mm:ss after 'T'");
  if (mo < 1 || mo > 12 || d < 1 || d > static_cast<long>(days_in_month(y, mo)))
    return bad("no such date");
  if (h > 23 || mi > 59 || se > 59) {
    // A leap second (23:59:60 UTC) has no place on the estimator's time
    // scale, which counts 86400 s a day: read as second 0 of the next
    // minute it would repeat a second already taken and put every later
    // sample one second early.  Refused, with the remedy.
    if (se == 60 && mi == 59)
      return bad(
          "second 60, a leap second: boomtab.att/1 ISO times are read on a scale of "
          "86400 s a day; give the time column in seconds of a continuous scale (TAI, "
          "GPS) for a file across a leap second");
    return bad("hour, minute or second out of range");
  }
  double frac = 0;
  if (i < s.size() && (s[i] == '.' || s[i] == ',')) {
    ++i;
    double scale = 0.1;
    const size_t start = i;
    for (; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i, scale *= 0.1)
      frac += (s[i] - '0') * scale;
    if (i == start) return bad("empty fraction of a second");
  }
  long offset_s = 0;
  if (i >= s.size()) return bad("no zone: the format needs UTC, 'Z' or +00:00");
  if (s[i] == 'Z' || s[i] == 'z') {
    ++i;
  } else if (s[i] == '+' || s[i] == '-') {
    const int sign = s[i] == '+' ? 1 : -1;
    ++i;
    long oh = 0, om = 0;
    if (!digits(s, &i, 2, &oh)) return bad("zone offset needs hh");
    if (i < s.size() && s[i] == ':') ++i;
    if (!digits(s, &i, 2, &om) || oh > 23 || om > 59) return bad("zone offset needs hh:mm");
    offset_s = sign * (oh * 3600 + om * 60);
  } else {
    return bad("unexpected character after the seconds");
  }
  if (i != s.size()) return bad("trailing characters");
  const long days = days_from_civil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d));
  *seconds = static_cast<double>(days * 86400 + h * 3600 + mi * 60 + se - offset_s) + frac;
  return true;
}

std::string format_iso8601(double seconds) {
  double whole = std::floor(seconds);
  long us = std::lround((seconds - whole) * 1e6);
  if (us >= 1000000) {
    whole += 1;
    us -= 1000000;
  }
  const long t = static_cast<long>(whole);
  long days = t / 86400, rem = t % 86400;
  if (rem < 0) {
    rem += 86400;
    days -= 1;
  }
  long y;
  unsigned m, d;
  civil_from_days(days, &y, &m, &d);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04ld-%02u-%02uT%02ld:%02ld:%02ld.%06ldZ", y, m, d, rem / 3600,
                (rem / 60) % 60, rem % 60, us);
  return buf;
}

}  // namespace boomtab::att
