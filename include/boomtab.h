/* boomtab.h — the boomtab C99 table library: the whole API and its manual.
 *
 * A boomtab table (format: tables/FORMAT.md) holds, for one spacecraft at one
 * fuel fill fraction, the mass properties of the spacecraft as functions of
 * where a radial wire boom broke (or stopped deploying).  This library
 *
 *   - validates a table in a caller-owned buffer and keeps a view of it
 *     (bt_table_load; zero-copy: the buffer must outlive the view),
 *   - evaluates CM, inertia tensor, principal moments, major principal axis
 *     (MPA) and tilt angles for a boom state (bt_eval),
 *   - inverts the net MPA change PHI of one boom into the break location and
 *     its uncertainty (bt_invert, Eq. 35 of the paper), and
 *   - computes PHI from MPA directions before and after (bt_phi_from_mpa).
 *
 * Rules every function keeps (a flight-code contract):
 *   - C99, libc + libm only; no heap (malloc & co. are never referenced),
 *     no global mutable state, no recursion, no abort.
 *   - Every loop is bounded by a constant or by a count validated at load.
 *   - Every function is re-entrant and thread-safe: it touches only its
 *     arguments.  A loaded bt_table is read-only and may be shared by any
 *     number of threads.
 *   - Outputs are written only on BT_OK unless a function says otherwise.
 *   - Stack bounds quoted below are from gcc -fstack-usage on x86-64 (-O2);
 *     they are per call including callees, rounded up.
 *
 * Indices: booms are 0-based here (the command line is 1-based).
 * Units: SI (m, kg, kg m^2, rad) unless a name says _deg.
 * Frame: the Observatory Coordinate System (OCS), nominal spin axis +Z.
 */
#ifndef BOOMTAB_H
#define BOOMTAB_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------ version
 * The library's semantic version: the single source of it (mk/install.mk
 * reads these three lines for boomtab.pc).  Independent of the table
 * format version BT_FORMAT_MAJOR/MINOR below.  Plain integers (no suffix)
 * so they stringify and work in #if. */
#define BT_VERSION_MAJOR 0
#define BT_VERSION_MINOR 1
#define BT_VERSION_PATCH 0
#define BT_VERSION_STR2_(a, b, c) #a "." #b "." #c
#define BT_VERSION_STR_(a, b, c) BT_VERSION_STR2_(a, b, c)
#define BT_VERSION_STRING BT_VERSION_STR_(BT_VERSION_MAJOR, BT_VERSION_MINOR, BT_VERSION_PATCH)

/* ------------------------------------------------------------ limits */

#define BT_FORMAT_MAJOR 1u      /* loader rejects any other major */
#define BT_FORMAT_MINOR 0u      /* newest minor this library knows */
#define BT_MAX_BOOMS 8u         /* booms per table */
#define BT_MAX_PAIRS 32u        /* pair grids per table */
#define BT_MAX_KNOTS 1024u      /* knots per boom */
#define BT_MAX_PARTS 64u        /* part boundaries per boom */
#define BT_MAX_GRID 256u        /* nodes per pair-grid axis */
#define BT_MAX_LENGTH_M 1.0e6   /* boom length bound, m */
#define BT_MIN_SPACING_M 1.0e-6 /* smallest knot / grid-node step, m */
#define BT_NAME_BYTES 64u       /* spacecraft name field, NUL included */
#define BT_VERSION_BYTES 64u    /* generator version field, NUL included */

/* Tabulated quantities per boom and mode, in stored order. */
enum bt_quantity {
  BT_Q_TAU1 = 0, /* tan(phi1) of the MPA about this boom's own frame */
  BT_Q_TAU2,     /* tan(phi2) of the MPA about this boom's own frame */
  BT_Q_PHI,      /* net MPA change from intact, rad; non-increasing, 0 at L */
  BT_Q_CMX,
  BT_Q_CMY,
  BT_Q_CMZ, /* spacecraft CM, m */
  BT_Q_JXX,
  BT_Q_JYY,
  BT_Q_JZZ, /* inertia tensor about CM, kg m^2 */
  BT_Q_JXY,
  BT_Q_JXZ,
  BT_Q_JYZ, /* tensor elements (= -integral xy dm) */
  BT_Q_COUNT
};

/* Pair-grid quantities (interaction terms), in stored order. */
enum bt_pair_quantity {
  BT_PQ_TX = 0,
  BT_PQ_TY, /* tilt in OCS: mx/mz, my/mz */
  BT_PQ_CMX,
  BT_PQ_CMY,
  BT_PQ_CMZ,
  BT_PQ_JXX,
  BT_PQ_JYY,
  BT_PQ_JZZ,
  BT_PQ_JXY,
  BT_PQ_JXZ,
  BT_PQ_JYZ,
  BT_PQ_COUNT
};

/* How a shortened boom is shortened. */
enum bt_mode {
  BT_MODE_SEVERED = 0,    /* the lost part is gone */
  BT_MODE_UNDEPLOYED = 1, /* the missing length sits on the spool (body) */
  BT_MODE_COUNT = 2
};

/* ------------------------------------------------------------ status codes
 * 0 is success.  Ranges are reserved so later functions (e.g. bt_locate for
 * boom identification and fuel interpolation) add codes without renumbering:
 *   10..39  table load failures     40..79  input failures
 *   80..99  numerical failures      100..199 reserved for later functions */
enum bt_status {
  BT_OK = 0,

  BT_E_TRUNCATED = 10,      /* buffer shorter than the table says it is */
  BT_E_BAD_MAGIC = 11,      /* not a boomtab table (magic bytes) */
  BT_E_VERSION = 12,        /* unsupported format major version */
  BT_E_SIZE_MISMATCH = 13,  /* size fields disagree (header, directory,
                               section sizes, buffer length) */
  BT_E_CRC = 14,            /* CRC-32 does not match the contents */
  BT_E_COUNT = 15,          /* a count (booms, pairs, knots, parts, grid
                               nodes) is outside its limits */
  BT_E_RESERVED = 16,       /* a reserved field or flag bit is not zero */
  BT_E_STRING = 17,         /* text field not NUL-terminated / not zero-padded */
  BT_E_NONFINITE = 18,      /* a stored number is NaN or infinite */
  BT_E_RANGE = 19,          /* a stored value is outside its range (fuel
                               fraction, mass, length (0, 1e6 m], budget,
                               flag value,
                               pair boom/mode index, attachment on the axis) */
  BT_E_KNOTS = 20,          /* knots/grid nodes not increasing from 0 to the
                               boom length in steps >= BT_MIN_SPACING_M, or
                               part ends not increasing inside (0, L] */
  BT_E_NOT_MONOTONE = 21,   /* a monotone-flagged curve breaks the rules */
  BT_E_PHI_CURVE = 22,      /* PHI not flagged non-increasing, negative, or
                               not exactly 0 at X = L */
  BT_E_DUPLICATE_PAIR = 23, /* two pair grids for the same booms and modes */

  BT_E_NULL = 40,            /* a required pointer argument is NULL */
  BT_E_NOT_LOADED = 41,      /* the bt_table was not loaded successfully */
  BT_E_INPUT_NONFINITE = 42, /* an input number is NaN or infinite */
  BT_E_FRACTION = 43,        /* boom fraction < 0 or > 1 */
  BT_E_BOOM_INDEX = 44,      /* boom index not in the table */
  BT_E_BOOM_COUNT = 45,      /* state's boom count differs from the table's */
  BT_E_MODE = 46,            /* mode is not severed/undeployed */
  BT_E_SIGMA = 47,           /* sigma <= 0, or so large 3 sigma overflows */
  BT_E_UNSUPPORTED = 48,     /* unsupported state: three or more booms short */
  BT_E_NO_PAIR_GRID = 49,    /* two booms short, no pair grid for them/modes */
  BT_E_NO_SOLUTION = 50,     /* PHI outside the curve by more than its 3 sigma */
  BT_E_ZERO_VECTOR = 51,     /* an input direction is the zero vector */

  BT_E_NO_CONVERGENCE = 80, /* eigen-solve did not converge in its bound */
  BT_E_DEGENERATE = 81      /* MPA not defined (m_z <= 0 or zero length) */
};

/* A static, non-empty, distinct text for every code above; for any other
 * value the text "unknown boomtab status".  Never NULL.  Stack: < 64 B. */
const char *bt_strerror(int status);

/* CRC-32 (IEEE 802.3, reflected, as zlib's crc32()): pass crc = 0 to start,
 * feed the previous result to continue.  "123456789" -> 0xCBF43926.
 * Loops: 2 steps per byte (4-bit table).  Stack: < 64 B. */
uint32_t bt_crc32(uint32_t crc, const void *buf, size_t len);

/* ------------------------------------------------------------ table view
 * Filled by bt_table_load.  Plain data the caller allocates (2.7 KiB on LP64);
 * fields are documented so tools may read them, but only bt_table_load
 * writes them.  Byte offsets are into the caller's buffer `bytes`. */

typedef struct bt_budget { /* achieved fit error, from the generator */
  double tilt_deg, cm_m, inertia_rel, pair_tilt_deg;
  uint32_t samples;
} bt_budget;

typedef struct bt_boom_view {
  double length_m;
  double attachment_m[3];
  double u[3], v[3]; /* tilt frame: unit XY of attachment, Z x u */
  uint32_t n_knots, n_parts;
  uint32_t section_offset, section_bytes;
  uint32_t parts_offset;                      /* n_parts float64: part ends, ascending */
  uint32_t knots_offset;                      /* n_knots float64 */
  uint32_t coef_offset;                       /* float32 [mode][quantity][knot][y, dy] */
  int8_t monotone[BT_MODE_COUNT][BT_Q_COUNT]; /* +1, -1, 0 */
} bt_boom_view;

typedef struct bt_pair_view {
  uint32_t boom_i, boom_j; /* boom_i < boom_j */
  uint32_t mode_i, mode_j;
  uint32_t n_i, n_j; /* grid nodes per axis */
  uint32_t section_offset, section_bytes;
  uint32_t xi_offset, xj_offset; /* float64 nodes */
  uint32_t d_offset;             /* float32 [quantity][a][b][v, di, dj, dij] */
} bt_pair_view;

typedef struct bt_table {
  const unsigned char *bytes; /* the caller's buffer (not copied) */
  size_t size;                /* = total_bytes */
  uint32_t loaded;            /* BT_TABLE_LOADED once valid, else 0 */
  uint16_t version_major, version_minor;
  uint32_t header_bytes;
  uint32_t boom_count, pair_count;
  uint32_t crc32;
  uint64_t spacecraft_hash;
  double fuel_fraction, total_mass_kg;
  bt_budget budget;
  double intact_cm_m[3];
  double intact_inertia[6];      /* xx yy zz xy xz yz, tensor elements */
  double intact_tilt[2];         /* tx, ty */
  const char *spacecraft_name;   /* NUL-terminated, inside `bytes` */
  const char *generator_version; /* NUL-terminated, inside `bytes` */
  bt_boom_view boom[BT_MAX_BOOMS];
  bt_pair_view pair[BT_MAX_PAIRS];
  /* On a load failure: byte offset of the field that broke the rule (or
   * the buffer length for truncation), and the boom/pair/curve it belongs
   * to (-1 when not applicable).  For messages only. */
  uint32_t fail_offset;
  int32_t fail_section; /* -1 header, 0..7 boom, 100+p pair p */
  int32_t fail_curve;   /* mode * BT_Q_COUNT + quantity, or -1 */
} bt_table;

#define BT_TABLE_LOADED 0x42544142u /* "BTAB" */

/* Validates `len` bytes at `buf` against tables/FORMAT.md and fills `t` as a
 * view of them.  `len` must be exactly the table's size.  Checks, in order:
 * length and magic, major version, header and total sizes, CRC-32, every
 * header field, the section directory, then every section (counts, sizes,
 * finite values, knots, monotone rules, PHI rules, pair uniqueness).  The
 * first failure is returned; t->loaded is then 0 and t->fail_* say where.
 * Returns BT_OK, BT_E_NULL or one of the load codes 10..39.
 * Loops: O(total bytes) (one CRC pass, one pass over values).
 * Stack: < 256 B.  Buffer alignment: none needed (reads are byte-wise,
 * little-endian, so big-endian hosts read the same numbers). */
int bt_table_load(bt_table *t, const void *buf, size_t len);

/* One tabulated curve at X (clamped to [0, L]): value and d/dX.
 * Returns BT_OK, BT_E_NULL, BT_E_NOT_LOADED, BT_E_BOOM_INDEX, BT_E_MODE,
 * BT_E_RANGE (quantity), BT_E_INPUT_NONFINITE.
 * Loops: binary search, <= 32 steps.  Stack: < 192 B. */
int bt_curve_eval(const bt_table *t, unsigned boom, int mode, int quantity, double x_m, double *y,
                  double *dy);

/* ------------------------------------------------------------ evaluation */

typedef struct bt_boom_state {
  double fraction; /* remaining fraction f in [0, 1]; f < 1 is "shortened" */
  int mode;        /* enum bt_mode; checked even when f = 1 */
} bt_boom_state;

typedef struct bt_state {
  uint32_t n_booms;  /* must equal the table's boom_count */
  uint32_t ref_boom; /* reference boom for phi1/phi2 (0-based) */
  bt_boom_state boom[BT_MAX_BOOMS];
} bt_state;

/* Fills a state with all `n_booms` booms intact, severed mode, ref boom 0. */
void bt_state_init(bt_state *s, uint32_t n_booms);

typedef struct bt_eval_result {
  double cm_m[3];
  double inertia[3][3];        /* about the CM, OCS axes, tensor convention */
  double principal_moments[3]; /* descending */
  double principal_axes[3][3]; /* column k is the axis of moment k */
  double mpa[3];               /* unit, mpa[2] > 0, from the tilt curves */
  double phi1_deg, phi2_deg;   /* about the reference boom (README sec. 3) */
  uint32_t n_shortened;        /* booms with f < 1 */
} bt_eval_result;

/* Mass properties for a boom state.
 *  - all booms intact: the intact block;
 *  - one boom k shortened: boom k's curves at X = f L; the MPA is
 *    m ~ tau1 u_k + tau2 v_k + z;
 *  - two booms i < j shortened: q_i(Xi) + q_j(Xj) - q_intact + D_ij(Xi, Xj)
 *    for CM, inertia and the OCS tilt (tx, ty), with D from the pair grid
 *    for (i, j, mode_i, mode_j); none -> BT_E_NO_PAIR_GRID;
 *  - three or more: BT_E_UNSUPPORTED.
 * Principal moments/axes: bounded cyclic Jacobi (bt_eigen_sym3).
 * Returns BT_OK, BT_E_NULL, BT_E_NOT_LOADED, BT_E_BOOM_COUNT,
 * BT_E_BOOM_INDEX (ref boom), BT_E_INPUT_NONFINITE, BT_E_FRACTION,
 * BT_E_MODE, BT_E_UNSUPPORTED, BT_E_NO_PAIR_GRID, BT_E_NO_CONVERGENCE,
 * BT_E_DEGENERATE.
 * Loops: <= BT_MAX_BOOMS + BT_MAX_PAIRS + 4 binary searches + Jacobi bound.
 * Stack: < 1 KiB (640 B own + 352 B bt_eigen_sym3). */
int bt_eval(const bt_table *t, const bt_state *s, bt_eval_result *out);

/* Eigen-decomposition of a symmetric 3x3 matrix (only the upper triangle is
 * read) by cyclic Jacobi, at most BT_JACOBI_MAX_SWEEPS sweeps.  Values are
 * sorted descending; column k of `vectors` is the unit eigenvector of
 * values[k], sign fixed so its largest-magnitude component is positive.
 * Returns BT_OK, BT_E_NULL, BT_E_INPUT_NONFINITE, BT_E_NO_CONVERGENCE.
 * Stack: < 384 B. */
#define BT_JACOBI_MAX_SWEEPS 32
int bt_eigen_sym3(const double a[3][3], double values[3], double vectors[3][3]);

/* ------------------------------------------------------------ inversion */

typedef struct bt_invert_result {
  double x_m;           /* break location from the attachment */
  double f_b;           /* x_m / L */
  double dphi_dx;       /* PHI'(x_m), rad/m (<= 0) */
  double dphi;          /* the Delta PHI used: 3 sigma_phi, rad */
  double dx_3sigma_m;   /* Eq. 35: Delta PHI / |PHI'(x)|, capped at L */
  double interval_m[2]; /* [lo, hi]: PHI^-1(phi + dphi), PHI^-1(phi - dphi),
                           clipped to [0, L] */
  int clipped;          /* 1 if phi lay outside [0, PHI(0)] (within dphi) and
                           x_m was set to the nearer end */
} bt_invert_result;

/* Break location of boom `boom` (mode `mode`) from the observed net MPA
 * change `phi_rad`, with 1-sigma uncertainty `sigma_phi_rad` of PHI.
 * Delta PHI = 3 sigma_phi (3-sigma, as Eq. 35).  The paper takes Delta PHI
 * as twice the MPA 3-sigma error (PHI is a difference of two MPAs), so a
 * caller with an MPA 1-sigma s passes sigma_phi = 2 s; `boomtab invert`
 * takes S = MPA 3-sigma and passes sigma_phi = 2 S / 3, i.e. Delta PHI = 2 S.
 * PHI is non-increasing, so X is found in the segment whose end values
 * bracket phi, by safeguarded Newton/bisection on the cubic (<= 64 steps).
 * On a flat stretch the smallest X is returned; where PHI' = 0 the Eq. 35
 * width is capped at L.  phi outside [0, PHI(0)] by less than Delta PHI
 * clips to the nearer end (clipped = 1); by more -> BT_E_NO_SOLUTION.
 * Returns BT_OK, BT_E_NULL, BT_E_NOT_LOADED, BT_E_BOOM_INDEX, BT_E_MODE,
 * BT_E_INPUT_NONFINITE, BT_E_SIGMA, BT_E_NO_SOLUTION.
 * Loops: <= n_knots + 3 * 64 steps.  Stack: < 384 B. */
int bt_invert(const bt_table *t, unsigned boom, int mode, double phi_rad, double sigma_phi_rad,
              bt_invert_result *out);

/* PHI = the angle between two MPA directions (need not be unit), computed
 * as atan2(|a x b|, a . b) after scaling each by its largest component, so
 * it is accurate for tiny and for large angles.  Result in [0, pi].
 * Returns BT_OK, BT_E_NULL, BT_E_INPUT_NONFINITE, BT_E_ZERO_VECTOR.
 * Stack: < 128 B. */
int bt_phi_from_mpa(const double before[3], const double after[3], double *phi_rad);

/* ------------------------------------------------------------ fuel interpolation
 * Mass properties between tabulated fuel states.  A table holds one fuel
 * fill fraction; a caller with tables at several fractions of the same
 * spacecraft gets the properties at any fraction inside their range.
 * Codes 200..219 are reserved for this section. */

#define BT_FUEL_MAX_TABLES 64u /* tables per bt_eval_fuel / bt_fuel_select call */
#define BT_FUEL_MAX_NODES 4u   /* tables one result is interpolated from */

enum bt_fuel_status {
  BT_E_FUEL_COUNT = 200,      /* n_tables is 0 or > BT_FUEL_MAX_TABLES */
  BT_E_FUEL_SPACECRAFT = 201, /* tables' spacecraft hashes differ */
  BT_E_FUEL_BOOMS = 202,      /* tables' boom counts, lengths or attachments
                                 differ */
  BT_E_FUEL_DUPLICATE = 203,  /* two tables at the same fuel fraction */
  BT_E_FUEL_RANGE = 204       /* fuel outside [min, max] of the tables' fuel
                                 fractions (never extrapolated) */
};

/* Which tables bt_eval_fuel uses for `fuel`, and with which weights.
 * The tables need not be sorted (they are scanned, no heap).  They must all
 * be loaded and share spacecraft hash, boom count, boom lengths and
 * attachments, with distinct fuel fractions.  If `fuel` equals a table's
 * fraction exactly, that one table is used (n_used = 1, weight 1).
 * Otherwise the two tables bracketing `fuel` plus, where they exist, the
 * next ones outward (nearest first) up to BT_FUEL_MAX_NODES, and the
 * weights of the Lagrange polynomial through their fractions (cubic with 4
 * tables, so a 0.1 fuel step meets the MPA goal; see docs/api.md).  idx[]
 * are indices into tables[], in ascending fuel; weights sum to 1.
 * Returns BT_OK, BT_E_NULL, BT_E_NOT_LOADED, BT_E_INPUT_NONFINITE and the
 * codes 200..204.  On failure *bad_index (if not NULL) is the index of the
 * first offending table (or -1), for messages; it is written always.
 * Loops: <= n_tables^2 / 2 (distinct fuels) + 6 n_tables + 16 steps.
 * Stack: < 128 B. */
int bt_fuel_select(const bt_table *const tables[], unsigned n_tables, double fuel,
                   unsigned idx[BT_FUEL_MAX_NODES], double weight[BT_FUEL_MAX_NODES],
                   unsigned *n_used, int *bad_index);

/* Mass properties at fuel fill fraction `fuel` for boom state `s`:
 * bt_eval on each table bt_fuel_select picks, then the weighted sum of CM,
 * inertia tensor and OCS tilt (m_x/m_z, m_y/m_z); principal moments/axes,
 * MPA and phi1/phi2 are recomputed from the interpolated tensor and tilt.
 * n_shortened is as bt_eval's.  Returns BT_OK, the codes of bt_fuel_select
 * and those of bt_eval.
 * Loops: <= 4 bt_eval + bt_fuel_select + Jacobi bound.
 * Stack: < 1.75 KiB (592 B own + 992 B bt_eval; results are accumulated,
 * one bt_eval_result at a time). */
int bt_eval_fuel(const bt_table *const tables[], unsigned n_tables, double fuel, const bt_state *s,
                 bt_eval_result *out);

/* ------------------------------------------------------------ break location
 * Which boom broke, where, and how sure, from the whole 2-D MPA shift.
 *
 * Model.  The observed shift is s = t(after) - t(before), t = (m_x/m_z,
 * m_y/m_z) the OCS tilt of a measured MPA (scale-free: vectors need not be
 * unit).  Hypothesis (k, mode): s = d_k(X; fuel) + noise with d_k = t(X) -
 * t_intact from boom k's tau1/tau2 curves (t = tau1 u_k + tau2 v_k).
 * Noise per axis: 2 sigma^2 (two observations) + model_sigma^2 (table fit).
 * Fuel: d is interpolated linearly in the fill fraction between the two
 * tables that bracket it (central difference when it sits on a table), so
 * a Gaussian fuel error of 1-sigma fuel_sigma is marginalised exactly: it
 * adds fuel_sigma^2 g g^T to the covariance, g = dd/dfuel.
 * "No break": s = noise.  Priors: prior_no_break for "no break", the rest
 * split equally over booms and modes, uniform in X on [0, L].
 * Per hypothesis the likelihood over X is scanned on every knot interval
 * cut into BT_LOCATE_SUB cells, with chord bounds so narrow dips between
 * samples are not missed, refined by golden section (ML X), and integrated
 * with a step set by the local likelihood width (evidence).  The interval
 * is the likelihood-ratio set {X : -2 ln L(X) <= min + BT_LOCATE_DCHI2}
 * (X is the one parameter; 9 = 3 sigma, 99.73 %, for 1 dof), a union of
 * segments clipped only by 0 and L. */

#define BT_LOCATE_MAX_TABLES 16u  /* tables (fuel states) per call */
#define BT_LOCATE_MAX_SEGMENTS 8u /* interval segments per candidate */
#define BT_LOCATE_SUB 16u         /* scan cells per knot interval */
#define BT_LOCATE_MAX_STEPS 512u  /* integration steps per scan cell */
#define BT_LOCATE_DCHI2 9.0       /* likelihood-ratio level, 3 sigma 1 dof */
#define BT_LOCATE_FIT_CHI2 40.0   /* best -2 ln L above this: no hypothesis fits */

/* Status codes of bt_locate (range 100..199). */
enum bt_locate_status {
  BT_E_LOCATE_TABLES = 100,    /* no table, more than BT_LOCATE_MAX_TABLES, a
                                  table not loaded, or tables of different
                                  spacecraft (boom count / lengths) */
  BT_E_LOCATE_FUEL = 101,      /* fuel outside [0, 1], fuel_sigma < 0, or two
                                  tables at the same fuel fraction */
  BT_E_LOCATE_PRIOR = 102,     /* prior_no_break outside (0, 1) or
                                  model_sigma_rad < 0 */
  BT_E_LOCATE_DIRECTION = 103, /* an MPA has m_z <= 0: tilt undefined */
  BT_E_LOCATE_NO_FIT = 104     /* the shift is outside every curve: the
                                  smallest chi2 of all hypotheses (no-break
                                  included) is above BT_LOCATE_FIT_CHI2;
                                  out is still filled for diagnosis */
};

typedef struct bt_locate_options {
  double sigma_rad;       /* MPA 1-sigma per axis of each observation, > 0 */
  double fuel_fraction;   /* nominal fill fraction, [0, 1] */
  double fuel_sigma;      /* its 1-sigma, absolute, >= 0 (0: known) */
  double prior_no_break;  /* prior of "no break", (0, 1) */
  double model_sigma_rad; /* table-vs-model tilt 1-sigma per axis, >= 0 */
} bt_locate_options;

/* sigma 0.001 deg, fuel from nothing (0.5), fuel_sigma 0, prior 0.5,
 * model_sigma 0. */
void bt_locate_options_init(bt_locate_options *o);

typedef struct bt_locate_candidate {
  uint32_t boom;       /* 0-based */
  int32_t mode;        /* enum bt_mode */
  double probability;  /* posterior */
  double log_evidence; /* ln of (1/L) int L(X) dX, same constant as no-break */
  double x_m, f_b;     /* maximum-likelihood X and X / L */
  double chi2_min;     /* shift chi2 r^T C^-1 r at x_m (2 dof) */
  uint32_t n_segments; /* 1..BT_LOCATE_MAX_SEGMENTS */
  int32_t merged;      /* 1: more segments than room, the last ones joined */
  double segment_m[BT_LOCATE_MAX_SEGMENTS][2]; /* ascending [lo, hi] */
} bt_locate_candidate;

typedef struct bt_locate_result {
  double no_break_probability;
  double chi2_no_break;        /* |s|^2 / (2 sigma^2 + model_sigma^2) */
  double shift[2];             /* observed OCS tilt shift s */
  uint32_t table_lo, table_hi; /* indices of the tables used for the fuel */
  double fuel_weight;          /* weight of table_hi at the nominal fuel */
  uint32_t n_candidates;       /* boom_count * 2, sorted by probability, desc */
  bt_locate_candidate candidate[BT_MAX_BOOMS * BT_MODE_COUNT];
} bt_locate_result;

/* Break location from MPAs before and after.  `tables` holds n_tables
 * loaded tables of one spacecraft at distinct fuel fractions (any order);
 * with one table fuel_sigma is ignored (no slope to propagate).
 * Returns BT_OK, BT_E_NULL, BT_E_INPUT_NONFINITE, BT_E_ZERO_VECTOR,
 * BT_E_SIGMA, BT_E_LOCATE_* (100..104).  On BT_E_LOCATE_NO_FIT out is
 * filled.  Loops: per boom and mode (n_knots - 1) * BT_LOCATE_SUB cells,
 * each <= BT_LOCATE_MAX_STEPS steps plus bounded golden/bisection (<= 80),
 * in a scan pass and an integration pass; the integration pass runs once
 * more if its finer steps find a lower minimum than the scan (tables
 * adversarial enough for that occur only under fuzzing).
 * Stack: < 2 KiB plus the caller's bt_locate_result (about 3.6 KiB). */
int bt_locate(const bt_table *const *tables, uint32_t n_tables, const double before[3],
              const double after[3], const bt_locate_options *opt, bt_locate_result *out);

/* The likelihood bt_locate scans, for plots and checks: -2 ln L(X) of
 * hypothesis (boom, mode) at the n_x locations x_m[] (each in [0, L]), in
 * bt_locate's constant (the no-break hypothesis has chi2_no_break), so
 * {X : neg2ll <= chi2_min-point value + BT_LOCATE_DCHI2} is the candidate's
 * interval.  Same inputs and checks as bt_locate.
 * Returns BT_OK, BT_E_NULL, BT_E_INPUT_NONFINITE, BT_E_ZERO_VECTOR,
 * BT_E_SIGMA, BT_E_LOCATE_TABLES..BT_E_LOCATE_DIRECTION, BT_E_BOOM_INDEX,
 * BT_E_MODE, BT_E_FRACTION (an X outside [0, L]).
 * Loops: n_x evaluations (4 curve look-ups each).  Stack: < 1 KiB. */
int bt_locate_neg2ll(const bt_table *const *tables, uint32_t n_tables, const double before[3],
                     const double after[3], const bt_locate_options *opt, unsigned boom, int mode,
                     uint32_t n_x, const double *x_m, double *neg2ll);

#ifdef __cplusplus
}
#endif
#endif /* BOOMTAB_H */
