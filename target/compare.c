/* Compares a target's vector output with the host's, line by line: the
 * same number of lines, the same tokens, and every token that is a number
 * on both sides equal to REL relative (|a - b| <= REL max(|a|, |b|); equal
 * values, including both zero, always pass).  A number right after a
 * token ending in '~' is a minimiser (bt_locate's golden-section X) or a
 * value taken there: the function is flat at its minimum, so one rounding
 * of difference in the function's value (libm's last bit differs between
 * targets) moves the minimiser by about sqrt(eps) of the interval, and a
 * minimum near zero (a perfect fit, chi2 ~ 1e-15 or below) by as much
 * relative; these are compared to ARGMIN_REL relative to the larger of
 * their magnitude and 1 (X in m, a fuel fraction, a dimensionless chi2:
 * below 1 a difference of 1e-6 is far below any meaning), and their
 * largest difference reported apart.  Prints the largest relative
 * difference and the first mismatches.  Exit 0 when everything agrees.
 * Usage: compare HOST.txt TARGET.txt [REL] [LABEL] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define LINE_BYTES 4096
#define MAX_REPORTS 10
#define ARGMIN_REL 1e-6

/* Next whitespace-separated token of *s into tok; 0 at the end. */
static int next_token(const char **s, char *tok, size_t cap) {
  size_t n = 0;
  while (**s == ' ' || **s == '\t') (*s)++;
  if (**s == '\0') return 0;
  while (**s != '\0' && **s != ' ' && **s != '\t') {
    if (n + 1 < cap) tok[n++] = **s;
    (*s)++;
  }
  tok[n] = '\0';
  return 1;
}

static int number(const char *s, double *v) {
  char *end;
  *v = strtod(s, &end);
  return end != s && *end == '\0';
}

int main(int argc, char **argv) {
  FILE *fh, *ft;
  static char lh[LINE_BYTES], lt[LINE_BYTES], worst_line[LINE_BYTES];
  char a[LINE_BYTES], b[LINE_BYTES];
  double rel = argc > 3 ? atof(argv[3]) : 1e-12, worst = 0.0, worst_argmin = 0.0;
  unsigned long argmins = 0;
  const char *label = argc > 4 ? argv[4] : "target";
  unsigned long line = 0, values = 0, identical = 0, bad = 0;
  if (argc < 3) {
    fprintf(stderr, "usage: %s HOST.txt TARGET.txt [REL] [LABEL]\n", argv[0]);
    return 2;
  }
  fh = fopen(argv[1], "r");
  ft = fopen(argv[2], "r");
  if (!fh || !ft) {
    fprintf(stderr, "compare: cannot open %s\n", !fh ? argv[1] : argv[2]);
    return 2;
  }
  for (;;) {
    const char *gh = fgets(lh, sizeof lh, fh), *gt = fgets(lt, sizeof lt, ft);
    const char *ph = lh, *pt = lt;
    if (!gh && !gt) break;
    line++;
    if (!gh || !gt) {
      printf("%s: line %lu: the %s output ends early\n", label, line, !gh ? "host" : "target");
      bad++;
      break;
    }
    lh[strcspn(lh, "\r\n")] = '\0';
    lt[strcspn(lt, "\r\n")] = '\0';
    a[0] = '\0';
    for (;;) {
      const size_t prev = strlen(a);
      const int argmin = prev > 0 && a[prev - 1] == '~';
      int more_h = next_token(&ph, a, sizeof a), more_t = next_token(&pt, b, sizeof b);
      double x, y;
      if (!more_h && !more_t) break;
      if (more_h != more_t) {
        if (bad++ < MAX_REPORTS)
          printf("%s: line %lu: token count differs\n  host:   %s\n  target: %s\n", label, line, lh,
                 lt);
        break;
      }
      if (number(a, &x) && number(b, &y)) {
        double d, scale;
        values++;
        if (argmin) argmins++;
        if (x == y || (x != x && y != y)) {
          identical++;
          continue;
        }
        d = fabs(x - y);
        scale = fmax(fabs(x), fabs(y));
        if (argmin) scale = fmax(scale, 1.0);
        d = scale > 0.0 ? d / scale : d;
        if (argmin) {
          if (!(d <= worst_argmin)) worst_argmin = d;
          if (!(d <= ARGMIN_REL) && bad++ < MAX_REPORTS)
            printf("%s: line %lu: minimiser %s vs %s (relative %.3g)\n  %s\n", label, line, a, b, d,
                   lh);
          continue;
        }
        if (!(d <= worst)) {
          worst = d;
          strcpy(worst_line, lh);
        }
        if (!(d <= rel) && bad++ < MAX_REPORTS)
          printf("%s: line %lu: %s vs %s (relative %.3g)\n  %s\n", label, line, a, b, d, lh);
      } else if (strcmp(a, b) != 0) {
        if (bad++ < MAX_REPORTS)
          printf("%s: line %lu: '%s' vs '%s'\n  host:   %s\n  target: %s\n", label, line, a, b, lh,
                 lt);
      }
    }
  }
  printf(
      "%s: %lu lines, %lu numbers (%lu bit-identical), max relative difference %.3g%s%s%s, %lu "
      "mismatches (tolerance %.0e)\n",
      label, line, values, identical, worst, worst > 0.0 ? " at \"" : "",
      worst > 0.0 ? worst_line : "", worst > 0.0 ? "\"" : "", bad, rel);
  if (argmins > 0)
    printf("%s: %lu minimisers (~), max relative difference %.3g (tolerance %.0e)\n", label,
           argmins, worst_argmin, ARGMIN_REL);
  fclose(fh);
  fclose(ft);
  return bad == 0 && line > 0 ? 0 : 1;
}
