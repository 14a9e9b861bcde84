/* Runs the fuzz harness (fuzz_table.c) once on every file given, or on every
 * regular file of every directory given, without libFuzzer: so any compiler
 * can replay a corpus, e.g. gcc --coverage for `make coverage`.
 *   replay FILE-or-DIR...   prints how many inputs it ran; exit 0 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
extern int fuzz_every_locate; /* fuzz_table.c: 1 runs bt_locate on every input */

#define MAX_INPUT (1u << 20)

static unsigned char input[MAX_INPUT];

static int run_file(const char *path) {
  FILE *f = fopen(path, "rb");
  size_t n;
  if (f == NULL) {
    perror(path);
    return 1;
  }
  n = fread(input, 1, sizeof input, f);
  fclose(f);
  LLVMFuzzerTestOneInput(input, n);
  return 0;
}

int main(int argc, char **argv) {
  unsigned long runs = 0;
  int i;
  fuzz_every_locate = 1;
  for (i = 1; i < argc; i++) {
    struct stat st;
    DIR *d;
    struct dirent *e;
    if (stat(argv[i], &st) != 0) continue; /* an optional corpus that is not there */
    if (!S_ISDIR(st.st_mode)) {
      if (run_file(argv[i]) != 0) return 1;
      runs++;
      continue;
    }
    if ((d = opendir(argv[i])) == NULL) continue;
    while ((e = readdir(d)) != NULL) {
      char path[4096];
      struct stat fs;
      snprintf(path, sizeof path, "%s/%s", argv[i], e->d_name);
      if (stat(path, &fs) != 0 || !S_ISREG(fs.st_mode)) continue;
      if (run_file(path) != 0) return 1;
      runs++;
    }
    closedir(d);
  }
  printf("replay: %lu inputs\n", runs);
  return 0;
}
