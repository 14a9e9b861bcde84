/* bench-crc-small: bt_table_load with the byte-wise CRC (BT_CRC_SMALL, as
 * built for the Cortex-M4) against the production slice-by-8 loader, in
 * one process on one table.
 *
 *   crc_small TABLE.btab
 *
 * The small loader is lib/table.c and lib/crc32.c compiled once more with
 * -DBT_CRC_SMALL and the two entry points renamed (mk/bench.mk), so both
 * run the same validation code.  Timing: ROUNDS interleaved rounds, each
 * REPS loads with one loader then REPS with the other; per round ns per
 * load and the ratio small / fast; printed are the medians of both and of
 * the ratios (the machine is shared: ratios move much less than times). */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "boomtab.h"

int bt_table_load_small(bt_table *t, const void *buf, size_t len);

#define ROUNDS 41
#define REPS 300

static unsigned char buf[1 << 20];
static bt_table tab;
static volatile int sink;

static double now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median(double *v, int n) {
  qsort(v, (size_t)n, sizeof *v, cmp_double);
  return v[n / 2];
}

static double time_loads(int (*load)(bt_table *, const void *, size_t), size_t n) {
  const double t0 = now_ns();
  int i;
  for (i = 0; i < REPS; i++) sink = load(&tab, buf, n);
  return (now_ns() - t0) / REPS;
}

int main(int argc, char **argv) {
  double fast[ROUNDS], small[ROUNDS], ratio[ROUNDS];
  FILE *f;
  size_t n;
  int r, rc;
  if (argc != 2) {
    fprintf(stderr, "usage: %s TABLE.btab\n", argv[0]);
    return 2;
  }
  if ((f = fopen(argv[1], "rb")) == NULL) {
    perror(argv[1]);
    return 1;
  }
  n = fread(buf, 1, sizeof buf, f);
  fclose(f);
  if ((rc = bt_table_load(&tab, buf, n)) != BT_OK ||
      (rc = bt_table_load_small(&tab, buf, n)) != BT_OK) {
    fprintf(stderr, "%s: %s\n", argv[1], bt_strerror(rc));
    return 1;
  }
  for (r = 0; r < ROUNDS; r++) {
    fast[r] = time_loads(bt_table_load, n);
    small[r] = time_loads(bt_table_load_small, n);
    ratio[r] = small[r] / fast[r];
  }
  printf("bt_table_load on %s (%zu B), median of %d rounds of %d loads each:\n", argv[1], n, ROUNDS,
         REPS);
  printf("  slice-by-8 CRC      %8.0f ns  (%.1f us per 16 KiB)\n", median(fast, ROUNDS),
         median(fast, ROUNDS) * 16384.0 / (double)n / 1e3);
  printf("  BT_CRC_SMALL        %8.0f ns  (%.1f us per 16 KiB)\n", median(small, ROUNDS),
         median(small, ROUNDS) * 16384.0 / (double)n / 1e3);
  printf("  small / slice-by-8  %8.2f    (median of the per-round ratios)\n",
         median(ratio, ROUNDS));
  return 0;
}
