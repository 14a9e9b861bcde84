/* Test-harness shim for the PowerPC vector run only (linked into the
 * qemu-ppc build, never into the library).
 *
 * Debian 12's static glibc libm (atan2 and others, via SET_RESTORE_ROUND)
 * executes the ISA 3.0 "mffs" variants mffscrn/mffscrni/mffsl/mffsce.  The
 * ISA defines them to behave as plain mffs on older processors, and glibc
 * relies on that (it then sets the rounding mode itself when AT_HWCAP2 lacks
 * ARCH_3_00).  QEMU 7.2's 32-bit CPUs instead raise SIGILL.  This handler
 * does what the ISA says an older processor does: FRT <- FPSCR, next
 * instruction.  Anything else that faults is re-raised unchanged.
 * Needs POSIX signals, so it is built as gnu99, apart from the C99 code. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ucontext.h>

static volatile sig_atomic_t emulated;

static void on_sigill(int sig, siginfo_t *si, void *ctx) {
  ucontext_t *uc = (ucontext_t *)ctx;
  mcontext_t *mc = uc->uc_mcontext.uc_regs;
  unsigned long nip = mc->gregs[32];
  unsigned insn = *(const unsigned *)nip;
  unsigned op = insn >> 26, xo = (insn >> 1) & 0x3FFu, sub = (insn >> 16) & 0x1Fu;
  unsigned frt = (insn >> 21) & 0x1Fu;
  (void)si;
  if (op == 63u && xo == 583u &&
      (sub == 1u || sub == 20u || sub == 21u || sub == 22u || sub == 23u || sub == 24u)) {
    double fpscr = mc->fpregs.fpscr; /* low word holds FPSCR */
    unsigned long long bits;
    memcpy(&bits, &fpscr, sizeof bits);
    bits = 0xFFF8000000000000ull | (bits & 0xFFFFFFFFull);
    memcpy(&mc->fpregs.fpregs[frt], &bits, sizeof bits);
    mc->gregs[32] = nip + 4u;
    emulated++;
    return;
  }
  signal(sig, SIG_DFL); /* not ours: fault again, for real */
}

/* Tells the run how often QEMU needed the help (0 once QEMU is fixed). */
static void report(void) {
  fprintf(stderr, "ppc_mffs: %ld mffs-family instructions emulated\n", (long)emulated);
}

__attribute__((constructor)) static void install(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_sigaction = on_sigill;
  sa.sa_flags = SA_SIGINFO;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGILL, &sa, NULL);
  atexit(report);
}
