/* Shared test helpers for the cmocka suites (C and C++).
 *
 * cmocka 1.1.5 compares only floats, in single precision. assert_near()
 * compares doubles with an absolute tolerance and fails on NaN and on
 * infinities, so a test can never pass because a value went non-finite.
 * This header includes cmocka itself (with C linkage for C++ tests); in C++
 * include it after the C++ standard headers, since cmocka's fail() macro
 * clashes with <ios>. */
#ifndef BT_TEST_H
#define BT_TEST_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#ifdef __cplusplus
extern "C" {
#endif
#include <cmocka.h>
#ifdef __cplusplus
}
#endif

/* cmocka's own failure path with a message (print_error + _fail). */
#define bt_fail_msg(msg, file, line) \
  do {                               \
    print_error("%s\n", (msg));      \
    _fail((file), (line));           \
  } while (0)

static inline int bt_near_check_(double actual, double expected, double tol, const char *a_txt,
                                 const char *e_txt, const char *file, int line) {
  if (!isfinite(actual) || !isfinite(expected) || !isfinite(tol) || tol < 0 ||
      fabs(actual - expected) > tol) {
    char msg[512];
    snprintf(msg, sizeof msg, "%s = %.17g, expected %s = %.17g within %.3g (diff %.3g)", a_txt,
             actual, e_txt, expected, tol, fabs(actual - expected));
    bt_fail_msg(msg, file, line);
    return 0;
  }
  return 1;
}

/* |actual - expected| <= tol, both finite. */
#define assert_near(actual, expected, tol)                                                \
  bt_near_check_((double)(actual), (double)(expected), (double)(tol), #actual, #expected, \
                 __FILE__, __LINE__)

/* |actual - expected| <= rel * max(|expected|, floor), both finite. */
#define assert_rel_near(actual, expected, rel, floor_)                                    \
  bt_near_check_((double)(actual), (double)(expected),                                    \
                 (double)(rel)*fmax(fabs((double)(expected)), (double)(floor_)), #actual, \
                 #expected, __FILE__, __LINE__)

/* Finite value. */
#define assert_finite(x)                                                 \
  do {                                                                   \
    if (!isfinite((double)(x))) {                                        \
      char m_[160];                                                      \
      snprintf(m_, sizeof m_, "%s = %g is not finite", #x, (double)(x)); \
      bt_fail_msg(m_, __FILE__, __LINE__);                               \
    }                                                                    \
  } while (0)

#endif
