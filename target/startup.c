/* Bare-metal start-up for the Cortex-M4 of QEMU's mps2-an386 board: the
 * vector table, a reset handler and the stubs newlib expects when linked
 * with -nostartfiles.  Semihosting (rdimon) carries stdout and the exit
 * status back to the host; no UART driver is needed. */
#include <stdint.h>
#include <stdlib.h>

extern int main(void);
extern void initialise_monitor_handles(void);

/* From target/mps2-an386.ld. */
extern uint32_t __data_load__, __data_start__, __data_end__;
extern uint32_t __bss_start__, __bss_end__;
extern uint32_t __stack_top__;

void Reset_Handler(void);
void Fault_Handler(void);

/* newlib's __libc_init_array/__libc_fini_array call these; crt0 (left out
 * by -nostartfiles) would have provided them. */
void _init(void);
void _fini(void);
void _init(void) {}
void _fini(void) {}

/* A fault is reported and ends the run with a failure status instead of
 * spinning, so a broken build fails fast rather than waiting for the
 * timeout.  Nothing here may use the FPU: it may be what faulted. */
void Fault_Handler(void) {
  _Exit(99);
}

typedef void (*vector_fn)(void);

/* Initial SP, reset, NMI, HardFault, MemManage, BusFault, UsageFault. */
__attribute__((section(".vectors"), used))
const vector_fn bt_vectors[7] = {(vector_fn)(uintptr_t)&__stack_top__,
                                 Reset_Handler,
                                 Fault_Handler,
                                 Fault_Handler,
                                 Fault_Handler,
                                 Fault_Handler,
                                 Fault_Handler};

void Reset_Handler(void) {
  uint32_t *src = &__data_load__, *dst = &__data_start__;
  volatile uint32_t *cpacr = (volatile uint32_t *)0xE000ED88u;
  while (dst < &__data_end__) *dst++ = *src++;
  for (dst = &__bss_start__; dst < &__bss_end__;) *dst++ = 0u;
  /* CP10/CP11 full access: without it the first floating-point
   * instruction (hard-float ABI) raises a UsageFault. */
  *cpacr |= 0xFu << 20;
  __asm__ volatile("dsb\n\tisb" ::: "memory");
  initialise_monitor_handles();
  exit(main());
}
