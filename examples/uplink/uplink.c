/* uplink: the mass-properties step of an uplink-product pipeline.
 *
 * Given the current fuel fill fraction and boom state, it loads boomtab
 * tables of the spacecraft at several fuel states, checks they belong
 * together (and to the expected spacecraft), evaluates CM, inertia, principal
 * moments and MPA at that fuel with bt_eval_fuel, and writes a key,value,unit
 * CSV product (PRODUCT.md).  Every refusal names the file that caused it.
 *
 *   uplink --fuel F --booms f1,f2,f3,f4 [--undeployed K[,K...]]
 *          [--ref-boom R] [--spacecraft-hash H] --out product.csv
 *          --tables DIR-or-FILE...
 *
 * The files are read into one static pool (the library never allocates and
 * this program does not either); the library calls are the flight ones. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomtab.h"

#define MAX_FILES BT_MAX_TABLES
#define POOL_BYTES (8u << 20) /* all tables together; one table is ~16 KiB */
#define PATH_BYTES 1024

/* Interpolation budget on top of the tables' own error, from
 * tests/gen/test_fuel_interp.cpp (0.1 fuel step); written into the product
 * so a consumer knows what the numbers are good for. */
#define BUDGET_MPA_DEG 0.0005

static unsigned char pool[POOL_BYTES];
static bt_table tables[MAX_FILES];
static char names[MAX_FILES][PATH_BYTES];
static uint32_t n_files;
static size_t pool_used;

static int die(const char *fmt, const char *a, const char *b) {
  fprintf(stderr, "uplink: ");
  fprintf(stderr, fmt, a, b);
  fputc('\n', stderr);
  return 2;
}

/* Reads one file into the pool and validates it. */
static int load_file(const char *path) {
  FILE *f;
  long size;
  int rc;
  unsigned char *at = pool + pool_used;
  if (n_files >= MAX_FILES) return die("%s: more than 64 tables%s", path, "");
  if (strlen(path) >= PATH_BYTES) return die("%s: path too long%s", path, "");
  if (!(f = fopen(path, "rb"))) return die("%s: %s", path, strerror(errno));
  if (fseek(f, 0, SEEK_END) != 0 || (size = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
    fclose(f);
    return die("%s: cannot determine size%s", path, "");
  }
  if ((size_t)size > POOL_BYTES - pool_used) {
    fclose(f);
    return die("%s: tables exceed the %s buffer", path, "8 MiB");
  }
  if (fread(at, 1, (size_t)size, f) != (size_t)size) {
    fclose(f);
    return die("%s: read error%s", path, "");
  }
  fclose(f);
  rc = bt_table_load(&tables[n_files], at, (size_t)size);
  if (rc != BT_OK) return die("%s: not a valid table: %s", path, bt_strerror(rc));
  strcpy(names[n_files], path);
  pool_used += (size_t)size;
  n_files++;
  return 0;
}

static int ends_with(const char *s, const char *suffix) {
  size_t a = strlen(s), b = strlen(suffix);
  return a >= b && strcmp(s + a - b, suffix) == 0;
}

/* A directory contributes its *.btab files, in name order (so the product
 * lists them reproducibly). */
static int load_dir(const char *dir) {
  static char list[MAX_FILES][256];
  unsigned n = 0, i, j;
  struct dirent *e;
  DIR *d = opendir(dir);
  if (!d) return die("%s: %s", dir, strerror(errno));
  while ((e = readdir(d)) != NULL) {
    if (!ends_with(e->d_name, ".btab") || strlen(e->d_name) >= sizeof list[0]) continue;
    if (n >= MAX_FILES) {
      closedir(d);
      return die("%s: more than 64 tables%s", dir, "");
    }
    strcpy(list[n++], e->d_name);
  }
  closedir(d);
  if (n == 0) return die("%s: no *.btab tables in this directory%s", dir, "");
  for (i = 1; i < n; i++)
    for (j = i; j > 0 && strcmp(list[j - 1], list[j]) > 0; j--) {
      char t[256];
      strcpy(t, list[j]);
      strcpy(list[j], list[j - 1]);
      strcpy(list[j - 1], t);
    }
  for (i = 0; i < n; i++) {
    char path[PATH_BYTES];
    int rc;
    if (snprintf(path, sizeof path, ends_with(dir, "/") ? "%s%s" : "%s/%s", dir, list[i]) >=
        (int)sizeof path)
      return die("%s: path too long%s", dir, "");
    if ((rc = load_file(path)) != 0) return rc;
  }
  return 0;
}

static int load_arg(const char *p) {
  DIR *d = opendir(p);
  if (d) {
    closedir(d);
    return load_dir(p);
  }
  return load_file(p);
}

static int parse_double(const char *s, double *v) {
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return end != s && *end == '\0' && errno == 0;
}

static void usage(void) {
  fprintf(stderr,
          "usage: uplink --fuel F --booms f1,f2,... [--undeployed K[,K...]] [--ref-boom R]\n"
          "              [--spacecraft-hash H] --out product.csv --tables DIR-or-FILE...\n");
}

int main(int argc, char **argv) {
  double fuel = -1.0, fr[BT_MAX_BOOMS], w[BT_FUEL_MAX_NODES];
  uint32_t n_fr = 0, idx[BT_FUEL_MAX_NODES], n_used = 0, i, k, bad = BT_NO_INDEX;
  int undeployed[BT_MAX_BOOMS] = {0}, have_hash = 0, rc, a, ref = 1;
  uint64_t want_hash = 0;
  const char *out_path = NULL;
  const bt_table *tp[MAX_FILES];
  bt_state st;
  bt_eval_result r;
  FILE *out;
  const bt_table *t0;
  double fmin = 2.0, fmax = -1.0;

  for (a = 1; a < argc; a++) {
    const char *o = argv[a];
    if (strcmp(o, "--tables") == 0) {
      if (a + 1 >= argc) {
        usage();
        return 2;
      }
      while (a + 1 < argc && strncmp(argv[a + 1], "--", 2) != 0)
        if ((rc = load_arg(argv[++a])) != 0) return rc;
      continue;
    }
    if (a + 1 >= argc) {
      usage();
      return 2;
    }
    if (strcmp(o, "--fuel") == 0) {
      if (!parse_double(argv[++a], &fuel) || !(fuel >= 0.0 && fuel <= 1.0))
        return die("--fuel %s: expected a fill fraction in [0, 1]%s", argv[a], "");
    } else if (strcmp(o, "--booms") == 0) {
      char tmp[512], *tok, *save = NULL;
      if (strlen(argv[++a]) >= sizeof tmp) return die("--booms: too long%s%s", "", "");
      strcpy(tmp, argv[a]);
      for (tok = strtok_r(tmp, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (n_fr >= BT_MAX_BOOMS || !parse_double(tok, &fr[n_fr]))
          return die("--booms %s: expected up to 8 comma-separated fractions%s", argv[a], "");
        n_fr++;
      }
    } else if (strcmp(o, "--undeployed") == 0) {
      char tmp[128], *tok, *save = NULL;
      if (strlen(argv[++a]) >= sizeof tmp) return die("--undeployed: too long%s%s", "", "");
      strcpy(tmp, argv[a]);
      for (tok = strtok_r(tmp, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        long kk = strtol(tok, NULL, 10);
        if (kk < 1 || kk > (long)BT_MAX_BOOMS)
          return die("--undeployed %s: expected 1-based boom indices%s", argv[a], "");
        undeployed[kk - 1] = 1;
      }
    } else if (strcmp(o, "--ref-boom") == 0) {
      ref = atoi(argv[++a]);
    } else if (strcmp(o, "--spacecraft-hash") == 0) {
      char *end;
      errno = 0;
      want_hash = (uint64_t)strtoull(argv[++a], &end, 0);
      if (*end != '\0' || errno != 0)
        return die("--spacecraft-hash %s: expected a number (0x... for hex)%s", argv[a], "");
      have_hash = 1;
    } else if (strcmp(o, "--out") == 0) {
      out_path = argv[++a];
    } else {
      usage();
      return 2;
    }
  }
  if (fuel < 0.0 || n_fr == 0 || out_path == NULL || n_files == 0) {
    usage();
    return 2;
  }

  /* The expected spacecraft first: a table for another (or an older,
   * re-calibrated) spacecraft is stale, whatever else it agrees with. */
  for (i = 0; i < n_files; i++) {
    tp[i] = &tables[i];
    if (have_hash && tables[i].spacecraft_hash != want_hash) {
      char msg[160];
      snprintf(msg, sizeof msg, "spacecraft hash 0x%016" PRIx64 ", expected 0x%016" PRIx64,
               tables[i].spacecraft_hash, want_hash);
      return die("%s: stale or wrong table: %s", names[i], msg);
    }
    if (tables[i].fuel_fraction < fmin) fmin = tables[i].fuel_fraction;
    if (tables[i].fuel_fraction > fmax) fmax = tables[i].fuel_fraction;
  }
  /* Then that they form one table set, naming the table that does not. */
  rc = bt_table_set_check(tp, n_files, &bad);
  if (rc != BT_OK) {
    if (bad != BT_NO_INDEX) return die("%s: refused: %s", names[bad], bt_strerror(rc));
    return die("tables: %s%s", bt_strerror(rc), "");
  }
  rc = bt_fuel_select(tp, n_files, fuel, idx, w, &n_used);
  if (rc == BT_E_FUEL_RANGE) {
    char msg[160];
    snprintf(msg, sizeof msg, "fuel %.6g outside the tables' range [%.6g, %.6g]", fuel, fmin, fmax);
    return die("%s (tables from %s ...; no extrapolation)", msg, names[0]);
  }
  if (rc != BT_OK) return die("tables: %s%s", bt_strerror(rc), "");
  t0 = tp[idx[0]];
  if (n_fr != t0->boom_count) {
    char msg[96];
    snprintf(msg, sizeof msg, "%u boom fractions given, the tables have %u booms", n_fr,
             (unsigned)t0->boom_count);
    return die("--booms: %s%s", msg, "");
  }
  bt_state_init(&st, t0->boom_count);
  if (ref < 1 || (unsigned)ref > t0->boom_count)
    return die("--ref-boom: not a boom of the tables%s%s", "", "");
  st.ref_boom = (uint32_t)(ref - 1);
  for (k = 0; k < n_fr; k++) {
    st.boom[k].fraction = fr[k];
    st.boom[k].mode = undeployed[k] ? BT_MODE_UNDEPLOYED : BT_MODE_SEVERED;
  }
  rc = bt_eval_fuel(tp, n_files, fuel, &st, &r);
  if (rc != BT_OK) return die("evaluation failed: %s%s", bt_strerror(rc), "");

  if (!(out = fopen(out_path, "w"))) return die("%s: %s", out_path, strerror(errno));
  fprintf(out, "product_format,1,-\n");
  fprintf(out, "library_version,%s,-\n", BT_VERSION_STRING);
  fprintf(out, "spacecraft_name,%s,-\n", t0->spacecraft_name);
  fprintf(out, "spacecraft_hash,0x%016" PRIx64 ",-\n", t0->spacecraft_hash);
  fprintf(out, "generator_version,%s,-\n", t0->generator_version);
  fprintf(out, "fuel_fraction,%.17g,1\n", fuel);
  for (k = 0; k < n_fr; k++) {
    fprintf(out, "boom_%u_fraction,%.17g,1\n", k + 1, fr[k]);
    fprintf(out, "boom_%u_mode,%s,-\n", k + 1, undeployed[k] ? "undeployed" : "severed");
  }
  fprintf(out, "ref_boom,%d,-\n", ref);
  fprintf(out, "tables_used,%u,-\n", n_used);
  for (i = 0; i < n_used; i++) {
    const bt_table *t = tp[idx[i]];
    fprintf(out, "table_%u_file,%s,-\n", i + 1, names[idx[i]]);
    fprintf(out, "table_%u_fuel_fraction,%.17g,1\n", i + 1, t->fuel_fraction);
    fprintf(out, "table_%u_crc32,0x%08" PRIx32 ",-\n", i + 1, t->crc32);
    fprintf(out, "table_%u_weight,%.17g,1\n", i + 1, w[i]);
    if (strcmp(t->generator_version, t0->generator_version) != 0)
      fprintf(stderr, "uplink: note: %s has generator version %s, %s has %s\n", names[idx[i]],
              t->generator_version, names[idx[0]], t0->generator_version);
  }
  fprintf(out, "budget_table_tilt_deg,%.6g,deg\n", t0->budget.tilt_deg);
  fprintf(out, "budget_fuel_interp_mpa_deg,%.6g,deg\n", n_used > 1 ? BUDGET_MPA_DEG : 0.0);
  fprintf(out, "cm_x,%.17g,m\ncm_y,%.17g,m\ncm_z,%.17g,m\n", r.cm_m[0], r.cm_m[1], r.cm_m[2]);
  fprintf(out, "inertia_xx,%.17g,kg m^2\ninertia_yy,%.17g,kg m^2\ninertia_zz,%.17g,kg m^2\n",
          r.inertia[0][0], r.inertia[1][1], r.inertia[2][2]);
  fprintf(out, "inertia_xy,%.17g,kg m^2\ninertia_xz,%.17g,kg m^2\ninertia_yz,%.17g,kg m^2\n",
          r.inertia[0][1], r.inertia[0][2], r.inertia[1][2]);
  for (k = 0; k < 3; k++)
    fprintf(out, "principal_moment_%u,%.17g,kg m^2\n", k + 1, r.principal_moments[k]);
  fprintf(out, "mpa_x,%.17g,1\nmpa_y,%.17g,1\nmpa_z,%.17g,1\n", r.mpa[0], r.mpa[1], r.mpa[2]);
  fprintf(out, "phi1,%.17g,deg\nphi2,%.17g,deg\n", r.phi1_deg, r.phi2_deg);
  fprintf(out, "booms_shortened,%u,-\n", (unsigned)r.n_shortened);
  if (fclose(out) != 0) return die("%s: write error: %s", out_path, strerror(errno));
  printf("uplink: %s written (fuel %.4g from %u tables, MPA phi1 %.6f deg phi2 %.6f deg)\n",
         out_path, fuel, n_used, r.phi1_deg, r.phi2_deg);
  return 0;
}
