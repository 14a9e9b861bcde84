/* bt_strerror against BT_STATUS_LIST, the one list the enum and the texts
 * are generated from: a sweep of 0..255 (and values outside) finds every
 * listed code with its own distinct text and no text for any other value. */
#include <limits.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>
#include <cmocka.h>

#include "boomtab.h"

typedef struct code_entry {
  int code;
  const char *name, *text;
} code_entry;

#define CODE_ENTRY(name, value, text) {name, #name, text},
static const code_entry codes[] = {BT_STATUS_LIST(CODE_ENTRY)};
#define N_CODES (sizeof codes / sizeof codes[0])

static const char *unknown(void) {
  return bt_strerror(INT_MIN);
}

/* The listed code with value v, or NULL. */
static const code_entry *listed(int v) {
  size_t i;
  for (i = 0; i < N_CODES; i++)
    if (codes[i].code == v) return &codes[i];
  return NULL;
}

static void sweep_finds_every_code_and_nothing_else(void **state) {
  size_t found = 0;
  int v;
  (void)state;
  assert_non_null(unknown());
  assert_true(strlen(unknown()) > 0);
  for (v = -3; v <= 258; v++) {
    const code_entry *e = listed(v);
    const char *s = bt_strerror(v);
    assert_non_null(s);
    if (e == NULL) {
      assert_string_equal(s, unknown());
      continue;
    }
    found++;
    assert_string_equal(s, e->text);
    assert_true(strlen(s) > 0);
    assert_string_not_equal(s, unknown());
  }
  assert_int_equal(found, N_CODES);
  assert_string_equal(bt_strerror(INT_MAX), unknown());
  assert_string_equal(bt_strerror(1000), unknown());
  assert_string_equal(bt_strerror(-1), unknown());
}

static void codes_and_texts_are_distinct(void **state) {
  size_t i, j;
  (void)state;
  for (i = 0; i < N_CODES; i++)
    for (j = 0; j < i; j++) {
      assert_int_not_equal(codes[i].code, codes[j].code);
      assert_string_not_equal(codes[i].text, codes[j].text);
      assert_string_not_equal(codes[i].name, codes[j].name);
    }
}

/* Every code lies in the range the header documents for it: 0, load
 * 10..39, input 40..79, numerical 80..99, table sets 100..119. */
static void ranges_are_kept(void **state) {
  size_t i;
  (void)state;
  assert_int_equal(BT_OK, 0);
  for (i = 0; i < N_CODES; i++) {
    const int c = codes[i].code;
    assert_true(c == 0 || (c >= 10 && c <= 39) || (c >= 40 && c <= 79) || (c >= 80 && c <= 99) ||
                (c >= 100 && c <= 119));
    assert_true(c <= 255); /* the sweep above covers them all */
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(sweep_finds_every_code_and_nothing_else),
      cmocka_unit_test(codes_and_texts_are_distinct),
      cmocka_unit_test(ranges_are_kept),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
