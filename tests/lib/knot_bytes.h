/* Helpers the knot tests share: table bytes written by hand, and a
 * reproducible random stream. */
#ifndef BT_TEST_KNOT_BYTES_H
#define BT_TEST_KNOT_BYTES_H

#include <stdint.h>
#include <string.h>

/* Little-endian binary64, the table's byte order, on any host. */
static inline void put_f64(unsigned char *p, double d) {
  uint64_t u;
  int i;
  memcpy(&u, &d, sizeof u);
  for (i = 0; i < 8; i++) p[i] = (unsigned char)(u >> (8 * i));
}

/* 53 bits of a 64-bit linear congruential stream. */
static inline uint64_t lcg(uint64_t *s) {
  *s = *s * 6364136223846793005ull + 1442695040888963407ull;
  return *s >> 11;
}

#endif
