/* libFuzzer harness: any bytes -> load; a table that loads -> every public
 * function of the library, with the results' invariants checked (a broken
 * invariant traps, so the fuzzer reports it like a crash).  Inputs that fail
 * only on the CRC are retried with the CRC recomputed, so mutations reach the
 * validators behind it.
 *
 * Multi-table functions get a table set made from the input: the loaded
 * table and two copies at other fuel fractions with their intact block
 * moved (header fields only, so the copies load whenever the original does),
 * plus sets broken on purpose (another spacecraft, a duplicate fuel).
 * Invariants: outputs finite; a unit MPA with m_z > 0; principal moments
 * descending; interpolation weights summing to 1 over tables in ascending
 * fuel; on a table's fuel, bt_eval_fuel equal to bt_eval; probabilities in
 * [0, 1] summing to 1; ML X and every interval inside [0, L]; every status
 * code with a text. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../../lib/bt_format.h"
#include "boomtab.h"

#define CHECK(c)                \
  do {                          \
    if (!(c)) __builtin_trap(); \
  } while (0)

#define N_SET 3

static double pick(const uint8_t *d, size_t n, size_t i) {
  return n ? (double)d[i % n] / 255.0 : 0.5;
}

/* 1: bt_locate on every input.  replay.c sets it, because a replay of the
 * corpus (make coverage, make fuzz-replay) must run the locate of every
 * regression input; under libFuzzer it stays 0 (one input in 64, below). */
int fuzz_every_locate = 0;

/* FNV-1a over the whole input: changes with every mutation.  Not the
 * library's bt_crc32: a table ends in the CRC of all bytes before it, so
 * the CRC of a whole valid table is one constant residue, and every valid
 * input would make the same choice. */
static uint32_t fnv1a(const uint8_t *d, size_t n) {
  uint32_t h = 2166136261u;
  size_t i;
  for (i = 0; i < n; i++) h = (h ^ d[i]) * 16777619u;
  return h;
}

static void put_u64(uint8_t *p, uint64_t v) {
  int i;
  for (i = 0; i < 8; i++) p[i] = (uint8_t)(v >> (8 * i));
}
static void put_f64(uint8_t *p, double d) {
  uint64_t u;
  memcpy(&u, &d, 8);
  put_u64(p, u);
}
static void fix_crc(uint8_t *p, size_t n) {
  const uint32_t crc = bt_crc32(0, p, n - BT_CRC_BYTES);
  int i;
  for (i = 0; i < 4; i++) p[n - BT_CRC_BYTES + (size_t)i] = (uint8_t)(crc >> (8 * i));
}

static void check_result(const bt_eval_result *r) {
  int i, j;
  for (i = 0; i < 3; i++) {
    CHECK(isfinite(r->cm_m[i]) && isfinite(r->mpa[i]) && isfinite(r->principal_moments[i]));
    for (j = 0; j < 3; j++) CHECK(isfinite(r->inertia[i][j]) && isfinite(r->principal_axes[i][j]));
  }
  CHECK(r->mpa[2] > 0.0);
  CHECK(fabs(r->mpa[0] * r->mpa[0] + r->mpa[1] * r->mpa[1] + r->mpa[2] * r->mpa[2] - 1.0) < 1e-9);
  CHECK(r->principal_moments[0] >= r->principal_moments[1] &&
        r->principal_moments[1] >= r->principal_moments[2]);
  CHECK(isfinite(r->phi1_deg) && isfinite(r->phi2_deg));
}

static void check_eval(const bt_table *t, const bt_state *s) {
  bt_eval_result r;
  const int rc = bt_eval(t, s, &r);
  CHECK(bt_strerror(rc)[0] != 0);
  if (rc == BT_OK) check_result(&r);
}

/* A symmetric matrix from the input: values descending, A v = lambda v. */
static void check_eigen(const uint8_t *d, size_t n) {
  double a[3][3], w[3], v[3][3], scale = 0.0;
  int i, j, k;
  for (i = 0; i < 3; i++)
    for (j = i; j < 3; j++) {
      a[i][j] = a[j][i] =
          (pick(d, n, (size_t)(3 * i + j + 13)) - 0.5) * 2e3 * (i == j ? 1.0 : 1e-3);
      if (fabs(a[i][j]) > scale) scale = fabs(a[i][j]);
    }
  if (bt_eigen_sym3((const double(*)[3])a, w, v) != BT_OK) return;
  CHECK(w[0] >= w[1] && w[1] >= w[2]);
  for (k = 0; k < 3; k++)
    for (i = 0; i < 3; i++) {
      double av = 0.0;
      for (j = 0; j < 3; j++) av += a[i][j] * v[j][k];
      CHECK(fabs(av - w[k] * v[i][k]) <= 1e-9 * (scale + 1e-300));
    }
}

/* PHI between two directions from the input: in [0, pi] when defined, and
 * its sigma helper. */
static void check_phi(const uint8_t *d, size_t n) {
  double a[3], b[3], phi = -1.0;
  int i, rc;
  for (i = 0; i < 3; i++) {
    a[i] = pick(d, n, (size_t)i + 21) - 0.5;
    b[i] = pick(d, n, (size_t)i + 24) - 0.5;
  }
  rc = bt_phi_from_mpa(a, b, &phi);
  CHECK(rc == BT_OK || rc == BT_E_ZERO_VECTOR);
  if (rc == BT_OK) CHECK(phi >= 0.0 && phi <= 3.14159265358979324);
  CHECK(bt_phi_sigma_from_mpa_sigma(pick(d, n, 27)) == 2.0 * pick(d, n, 27));
}

/* bt_locate's invariants on one result (on `set`, at opt's fuel). */
static void check_locate_result(const bt_table *const set[], uint32_t n_set,
                                const bt_locate_options *o, const double before[3],
                                const double after[3], const bt_locate_result *r) {
  const bt_table *t = set[0];
  double sum = r->no_break_probability, f;
  uint32_t i, k;
  CHECK(r->no_break_probability >= 0.0 && r->no_break_probability <= 1.0);
  CHECK(r->n_candidates == t->boom_count * BT_MODE_COUNT);
  CHECK(r->table_lo < n_set && r->table_hi < n_set);
  CHECK(r->fuel_weight >= 0.0 && r->fuel_weight <= 1.0);
  for (i = 0; i < r->n_candidates; i++) {
    const bt_locate_candidate *c = &r->candidate[i];
    const double L = t->boom[c->boom].length_m;
    CHECK(c->probability >= 0.0 && c->probability <= 1.0);
    CHECK(i == 0 || r->candidate[i - 1].probability >= c->probability);
    CHECK(c->x_m >= 0.0 && c->x_m <= L && !isnan(c->chi2_min));
    CHECK(c->n_segments >= 1u && c->n_segments <= BT_LOCATE_MAX_SEGMENTS);
    for (k = 0; k < c->n_segments; k++)
      CHECK(c->segment_m[k][0] >= 0.0 && c->segment_m[k][0] <= c->segment_m[k][1] &&
            c->segment_m[k][1] <= L);
    sum += c->probability;
    CHECK(bt_locate_neg2ll(set, n_set, before, after, o, c->boom, c->mode, 1, &c->x_m, &f) ==
          BT_OK);
    CHECK(!isnan(f));
  }
  CHECK(fabs(sum - 1.0) < 1e-9);
}

/* One two-boom hypothesis on the set (the first compact section's booms and
 * modes, else booms 0 and 1): inside the booms, finite where it answers,
 * and a posterior in [0, 1] against the single-break result. */
static void check_locate_pair(const bt_table *const set[], uint32_t n_set,
                              const bt_locate_options *o, const double before[3],
                              const double after[3], const bt_locate_result *single,
                              const uint8_t *d, size_t n) {
  static bt_pair_candidate c; /* 10 KiB: off the fuzzer's stack */
  const bt_table *t = set[0];
  uint32_t bi = 0, bj = 1, mi = 0, mj = (uint32_t)(n ? d[(n / 3) % n] & 1u : 0u), a;
  double two;
  int rc;
  if (t->compact_count > 0u) {
    bi = t->compact[0].boom_i;
    bj = t->compact[0].boom_j;
    mi = t->compact[0].mode_i;
    mj = t->compact[0].mode_j;
  }
  rc = bt_locate_pair(set, n_set, before, after, o, bi, mi, bj, mj, &c);
  CHECK(bt_strerror(rc)[0] != 0);
  if (rc != BT_OK) return;
  CHECK(c.boom_i < c.boom_j && c.rank <= 2u && c.n_curve <= BT_PAIR_MAX_CURVE &&
        c.n_solutions <= BT_PAIR_MAX_STARTS);
  for (a = 0; a < 2; a++) {
    const double len = t->boom[a == 0 ? c.boom_i : c.boom_j].length_m;
    CHECK(c.x_m[a] >= 0.0 && c.x_m[a] <= len);
    CHECK(c.interval_m[a][0] <= c.x_m[a] && c.x_m[a] <= c.interval_m[a][1]);
  }
  CHECK(isfinite(c.neg2ll_min) && c.chi2_min >= 0.0 && !isnan(c.log_evidence));
  if (single == NULL) return;
  rc = bt_pair_posterior(single, 0.5, 0.05, &c, 1, &two);
  CHECK(rc == BT_OK || rc == BT_E_DEGENERATE);
  if (rc == BT_OK) CHECK(two >= 0.0 && two <= 1.0 && c.probability == 1.0);
}

/* Break location on a set: a shift from the input around the intact tilt. */
static void check_locate(const bt_table *const set[], uint32_t n_set, double fuel, const uint8_t *d,
                         size_t n) {
  const bt_table *t = set[0];
  double before[3], after[3];
  bt_locate_options o;
  bt_locate_result r;
  int rc;
  before[0] = t->intact_tilt[0];
  before[1] = t->intact_tilt[1];
  before[2] = 1.0;
  after[0] = before[0] + (pick(d, n, 3) - 0.5) * 2e-3;
  after[1] = before[1] + (pick(d, n, 5) - 0.5) * 2e-3;
  after[2] = 1.0;
  bt_locate_options_init(&o);
  o.fuel_fraction = fuel;
  o.fuel_sigma = pick(d, n, 7) * 0.02;
  o.mpa_sigma_rad = 1e-6 + pick(d, n, 11) * 1e-4;
  rc = bt_locate(set, n_set, before, after, &o, &r);
  CHECK(bt_strerror(rc)[0] != 0);
  if (rc == BT_OK || rc == BT_E_NO_FIT) check_locate_result(set, n_set, &o, before, after, &r);
  if (t->boom_count >= 2u)
    check_locate_pair(set, n_set, &o, before, after, rc == BT_OK ? &r : NULL, d, n);
}

/* Fuel interpolation on a set at `fuel`: weights summing to 1 over tables
 * in ascending fuel, and bt_eval_fuel's invariants. */
static void check_fuel(const bt_table *const set[], uint32_t n_set, double fuel,
                       const bt_state *s) {
  uint32_t idx[BT_FUEL_MAX_NODES], n_used = 0, i;
  double w[BT_FUEL_MAX_NODES], sum = 0.0;
  bt_eval_result r, one;
  int rc = bt_fuel_select(set, n_set, fuel, idx, w, &n_used);
  CHECK(rc == BT_OK || rc == BT_E_FUEL_RANGE);
  if (rc != BT_OK) {
    CHECK(bt_eval_fuel(set, n_set, fuel, s, &r) == BT_E_FUEL_RANGE);
    return;
  }
  CHECK(n_used >= 1u && n_used <= BT_FUEL_MAX_NODES && n_used <= n_set);
  for (i = 0; i < n_used; i++) {
    CHECK(idx[i] < n_set && isfinite(w[i]));
    CHECK(i == 0 || set[idx[i - 1]]->fuel_fraction < set[idx[i]]->fuel_fraction);
    sum += w[i];
  }
  CHECK(fabs(sum - 1.0) < 1e-9);
  rc = bt_eval_fuel(set, n_set, fuel, s, &r);
  CHECK(bt_strerror(rc)[0] != 0);
  if (rc != BT_OK) return;
  check_result(&r);
  if (n_used == 1u) { /* on a table: its own result, bit for bit */
    CHECK(bt_eval(set[idx[0]], s, &one) == BT_OK);
    CHECK(memcmp(&one, &r, offsetof(bt_eval_result, n_shortened)) == 0);
    CHECK(one.n_shortened == r.n_shortened);
  }
}

/* The loaded table and two copies at other fuels (intact block moved):
 * the table sets of the multi-table functions. */
typedef struct fuel_set {
  uint8_t *copy[N_SET - 1];
  bt_table tab[N_SET];
  const bt_table *set[N_SET];
} fuel_set;

static int make_set(fuel_set *fs, const bt_table *t, const uint8_t *d, size_t n) {
  const double f0 = t->fuel_fraction;
  int i;
  fs->tab[0] = *t;
  fs->set[0] = &fs->tab[0];
  for (i = 0; i < N_SET - 1; i++) {
    uint8_t *c = fs->copy[i] = (uint8_t *)malloc(t->size);
    /* distinct distances (0.05..0.25 and 0.3..0.5), so distinct fuels */
    const double df = i == 0 ? 0.05 + 0.2 * pick(d, n, 31) : -(0.3 + 0.2 * pick(d, n, 32));
    double f = f0 + df;
    if (c == NULL) return 0;
    if (f < 0.0 || f > 1.0) f = f0 - df; /* stay in [0, 1] */
    memcpy(c, t->bytes, t->size);
    put_f64(c + BT_HDR_FUEL_FRACTION, f);
    put_f64(c + BT_HDR_INTACT_TILT, t->intact_tilt[0] * (1.0 + 0.1 * df));
    put_f64(c + BT_HDR_INTACT_CM + 16u, t->intact_cm_m[2] + 1e-3 * df);
    fix_crc(c, t->size);
    CHECK(bt_table_load(&fs->tab[i + 1], c, t->size) == BT_OK);
    fs->set[i + 1] = &fs->tab[i + 1];
  }
  return 1;
}

/* The set check, on the set and on sets broken on purpose. */
static void check_sets(fuel_set *fs) {
  bt_table other = fs->tab[1];
  const bt_table *broken[N_SET];
  uint32_t bad = 0;
  CHECK(bt_table_set_check(fs->set, N_SET, &bad) == BT_OK && bad == BT_NO_INDEX);
  broken[0] = fs->set[0];
  broken[1] = fs->set[1];
  broken[2] = fs->set[0]; /* the same fuel twice */
  CHECK(bt_table_set_check(broken, N_SET, &bad) == BT_E_SET_FUEL_DUPLICATE && bad == 2u);
  other.spacecraft_hash ^= 1u; /* another spacecraft */
  broken[2] = &other;
  CHECK(bt_table_set_check(broken, N_SET, &bad) == BT_E_SET_SPACECRAFT && bad == 2u);
  other.loaded = 0;
  CHECK(bt_table_set_check(broken, N_SET, &bad) == BT_E_NOT_LOADED && bad == 2u);
  CHECK(bt_table_set_check(broken, 0, &bad) == BT_E_SET_COUNT && bad == BT_NO_INDEX);
}

static void exercise_set(const bt_table *t, const uint8_t *d, size_t n) {
  fuel_set fs;
  bt_state s;
  double lo = 2.0, hi = -1.0, fuel;
  int i;
  memset(&fs, 0, sizeof fs);
  if (make_set(&fs, t, d, n)) {
    check_sets(&fs);
    for (i = 0; i < N_SET; i++) {
      if (fs.tab[i].fuel_fraction < lo) lo = fs.tab[i].fuel_fraction;
      if (fs.tab[i].fuel_fraction > hi) hi = fs.tab[i].fuel_fraction;
    }
    fuel = lo + (hi - lo) * pick(d, n, 41);
    bt_state_init(&s, t->boom_count);
    s.boom[0].fraction = pick(d, n, 43);
    s.boom[0].mode = (uint32_t)(n ? d[43 % n] & 1u : 0u);
    check_fuel(fs.set, N_SET, fuel, &s);
    check_fuel(fs.set, N_SET, fs.tab[2].fuel_fraction, &s);
    check_fuel(fs.set, N_SET, hi + 1e-3 * (1.0 + pick(d, n, 45)), &s);
    /* A locate costs about 4.5 ms under the fuzzer's instrumentation, all
     * the rest of one input about 60 us: run it on one input in 64, chosen
     * by a hash of the whole input.  (A single byte would not do: every
     * input that runs locate finds new edges and joins the corpus, its
     * mutations keep that byte, and locate soon runs on most inputs.)
     * 10^7 inputs make about 1.6 x 10^5 locates. */
    if (n > 0 && (fuzz_every_locate || (fnv1a(d, n) & 63u) == 0u))
      check_locate(fs.set, d[n / 2] & 1u ? N_SET : 1u, d[n / 2] & 1u ? fuel : t->fuel_fraction, d,
                   n);
  }
  for (i = 0; i < N_SET - 1; i++) free(fs.copy[i]);
}

static void exercise_boom(const bt_table *t, uint32_t b, uint32_t m, const uint8_t *d, size_t n) {
  bt_state s;
  bt_invert_result r;
  double y, dy;
  const double f = pick(d, n, b * 2u + m), L = t->boom[b].length_m;
  uint32_t c;
  bt_state_init(&s, t->boom_count);
  s.ref_boom = b;
  s.boom[b].fraction = f;
  s.boom[b].mode = m;
  check_eval(t, &s);
  for (c = b + 1; c < t->boom_count; c++) { /* pairs, and a third boom */
    s.boom[c].fraction = pick(d, n, c + 7u);
    s.boom[c].mode = n ? (uint32_t)(d[c % n] & 1u) : BT_MODE_SEVERED;
    check_eval(t, &s);
    s.boom[c].fraction = 1.0;
  }
  CHECK(bt_curve_eval(t, b, m, BT_Q_PHI, 0.0, &y, &dy) == BT_OK);
  if (bt_invert(t, b, m, y * f * 1.2, 1e-6 + pick(d, n, b) * 1e-3, &r) == BT_OK) {
    CHECK(r.x_m >= 0.0 && r.x_m <= L);
    CHECK(r.interval_m[0] >= 0.0 && r.interval_m[1] <= L);
    CHECK(r.interval_m[0] <= r.x_m + 1e-9 * L && r.x_m <= r.interval_m[1] + 1e-9 * L);
    CHECK(r.dx_3sigma_m >= 0.0 && r.dx_3sigma_m <= L);
  }
}

/* bt_pair_tilt on every compact section (and a pair without one): finite
 * where it answers, the same state whichever boom comes first. */
static void exercise_compact(const bt_table *t, const uint8_t *d, size_t n) {
  uint32_t c;
  double a[2], b[2];
  for (c = 0; c < t->compact_count; c++) {
    const bt_compact_view *v = &t->compact[c];
    const double xi = pick(d, n, c + 40u) * t->boom[v->boom_i].length_m;
    const double xj = pick(d, n, c + 41u) * t->boom[v->boom_j].length_m;
    CHECK(bt_pair_tilt(t, v->boom_i, v->mode_i, xi, v->boom_j, v->mode_j, xj, a) == BT_OK);
    CHECK(isfinite(a[0]) && isfinite(a[1]));
    CHECK(bt_pair_tilt(t, v->boom_j, v->mode_j, xj, v->boom_i, v->mode_i, xi, b) == BT_OK);
    CHECK(a[0] == b[0] && a[1] == b[1]);
  }
  if (t->boom_count >= 2u) {
    const int rc = bt_pair_tilt(t, 0, 0, 0.5 * t->boom[0].length_m, 1, 1, 0.0, a);
    CHECK(rc == BT_OK || rc == BT_E_NO_PAIR_GRID);
    if (rc == BT_OK) CHECK(isfinite(a[0]) && isfinite(a[1]));
  }
}

static void exercise(const bt_table *t, const uint8_t *d, size_t n) {
  bt_state s;
  uint32_t b, m;
  exercise_compact(t, d, n);
  bt_state_init(&s, t->boom_count);
  check_eval(t, &s);
  check_eigen(d, n);
  check_phi(d, n);
  exercise_set(t, d, n);
  for (b = 0; b < t->boom_count; b++)
    for (m = 0; m < BT_MODE_COUNT; m++) exercise_boom(t, b, m, d, n);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  bt_table t;
  int rc = bt_table_load(&t, data, size);
  CHECK(bt_strerror(rc)[0] != 0);
  if (rc == BT_E_CRC) {
    uint8_t *copy = (uint8_t *)malloc(size);
    if (copy == NULL) return 0;
    memcpy(copy, data, size);
    fix_crc(copy, size);
    if (bt_table_load(&t, copy, size) == BT_OK) exercise(&t, data, size);
    free(copy);
    return 0;
  }
  if (rc == BT_OK)
    exercise(&t, data, size);
  else
    CHECK(t.loaded == 0 && t.fail_section <= BT_SECTION_COMPACT);
  return 0;
}
