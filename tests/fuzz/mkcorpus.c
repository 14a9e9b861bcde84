/* Writes the fixture tables (tests/lib/fixture.h) as seed files:
 *   mkcorpus DIR   ->  DIR/fixture-<booms>b-<knots>k[-pairs].btab */
#include <stdio.h>

#include "lib/fixture.h"

int main(int argc, char **argv) {
  static const fx_spec specs[] = {
      {4, 9, 3, 1}, {4, 12, 4, 0}, {1, 2, 0, 0}, {2, 5, 1, 1}, {8, 3, 0, 1}};
  static unsigned char buf[FX_CAP];
  size_t i;
  if (argc != 2) {
    fprintf(stderr, "usage: mkcorpus DIR\n");
    return 2;
  }
  for (i = 0; i < sizeof specs / sizeof specs[0]; i++) {
    char path[512];
    size_t n = fx_build(buf, sizeof buf, &specs[i]);
    FILE *f;
    snprintf(path, sizeof path, "%s/fixture-%ub-%uk%s.btab", argv[1], (unsigned)specs[i].n_booms,
             (unsigned)specs[i].n_knots, fx_pair_count(&specs[i]) ? "-pairs" : "");
    f = fopen(path, "wb");
    if (f == NULL || n == 0 || fwrite(buf, 1, n, f) != n || fclose(f) != 0) {
      perror(path);
      return 1;
    }
    printf("%s %zu bytes\n", path, n);
  }
  return 0;
}
