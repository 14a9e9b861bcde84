/* Status texts.  Each names the rule that was broken, so a tool can print
 * "file: text" and the user knows what to fix. */
#include "boomtab.h"

const char *bt_strerror(int status) {
  switch (status) {
    case BT_OK:
      return "success";
    case BT_E_TRUNCATED:
      return "table truncated: buffer shorter than its size fields";
    case BT_E_BAD_MAGIC:
      return "not a boomtab table (bad magic bytes)";
    case BT_E_VERSION:
      return "unsupported table format major version";
    case BT_E_SIZE_MISMATCH:
      return "table size fields disagree (header, directory, sections or length)";
    case BT_E_CRC:
      return "table CRC-32 mismatch (corrupted contents)";
    case BT_E_COUNT:
      return "table count out of limits (booms, pairs, knots, parts or grid nodes)";
    case BT_E_RESERVED:
      return "table reserved field or unknown required flag is not zero";
    case BT_E_STRING:
      return "table text field not NUL-terminated and zero-padded";
    case BT_E_NONFINITE:
      return "table holds a NaN or infinite number";
    case BT_E_RANGE:
      return "table value out of range (fraction, mass, length, budget, flag, index or attachment)";
    case BT_E_KNOTS:
      return "table knots or grid nodes not increasing from 0 to the boom length in steps >= 1 "
             "micrometre, or part ends out of (0, L]";
    case BT_E_NOT_MONOTONE:
      return "table monotone-flagged curve is not monotone (values or Fritsch-Carlson derivative "
             "bound)";
    case BT_E_PHI_CURVE:
      return "table PHI curve not flagged non-increasing, negative, or not 0 at the boom tip";
    case BT_E_DUPLICATE_PAIR:
      return "table has two pair grids for the same booms and modes";
    case BT_E_NULL:
      return "required pointer argument is NULL";
    case BT_E_NOT_LOADED:
      return "table view was not loaded successfully";
    case BT_E_INPUT_NONFINITE:
      return "input is NaN or infinite";
    case BT_E_FRACTION:
      return "boom fraction outside [0, 1]";
    case BT_E_BOOM_INDEX:
      return "boom index not in the table";
    case BT_E_BOOM_COUNT:
      return "state boom count differs from the table's";
    case BT_E_MODE:
      return "boom mode is neither severed nor undeployed";
    case BT_E_SIGMA:
      return "sigma must be > 0 (and 3 sigma finite)";
    case BT_E_UNSUPPORTED:
      return "unsupported state: three or more booms shortened";
    case BT_E_NO_PAIR_GRID:
      return "unsupported state: two booms shortened and the table has no pair grid for them and "
             "their modes";
    case BT_E_NO_SOLUTION:
      return "no solution: PHI outside the boom's curve by more than its uncertainty";
    case BT_E_ZERO_VECTOR:
      return "direction vector is zero";
    case BT_E_NO_CONVERGENCE:
      return "eigen-solve did not converge within its sweep bound";
    case BT_E_DEGENERATE:
      return "MPA undefined (degenerate tilt)";
    case BT_E_FUEL_COUNT:
      return "fuel interpolation: no tables, or more than BT_FUEL_MAX_TABLES";
    case BT_E_FUEL_SPACECRAFT:
      return "fuel interpolation: tables are for different spacecraft (hash differs)";
    case BT_E_FUEL_BOOMS:
      return "fuel interpolation: tables differ in boom count, length or attachment";
    case BT_E_FUEL_DUPLICATE:
      return "fuel interpolation: two tables at the same fuel fraction";
    case BT_E_FUEL_RANGE:
      return "fuel outside the tables' fuel range (no extrapolation)";
    case BT_E_LOCATE_TABLES:
      return "locate: no table, too many, one not loaded, or tables of different spacecraft";
    case BT_E_LOCATE_FUEL:
      return "locate: fuel fraction outside [0, 1], negative fuel sigma, or two tables at the same "
             "fuel";
    case BT_E_LOCATE_PRIOR:
      return "locate: no-break prior outside (0, 1) or negative model sigma";
    case BT_E_LOCATE_DIRECTION:
      return "locate: an MPA has a non-positive z component (tilt undefined)";
    case BT_E_LOCATE_NO_FIT:
      return "locate: the MPA shift lies outside every boom's curve (no hypothesis fits)";
    default:
      return "unknown boomtab status";
  }
}
