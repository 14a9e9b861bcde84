/* QEMU mps2-an386 (Cortex-M4): code and read-only data (the table array
 * too) in the 4 MiB SSRAM at 0 that the board boots from, data, bss, heap
 * and stack in the 4 MiB SSRAM at 0x20000000. */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

STACK_BYTES = 64K;

SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text*)
    KEEP(*(.init))
    KEEP(*(.fini))
    *(.rodata*)
    . = ALIGN(4);
  } > FLASH

  /* Exception unwind tables some newlib objects carry. */
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  .preinit_array : { PROVIDE_HIDDEN(__preinit_array_start = .); KEEP(*(.preinit_array*)); PROVIDE_HIDDEN(__preinit_array_end = .); } > FLASH
  .init_array : { PROVIDE_HIDDEN(__init_array_start = .); KEEP(*(SORT(.init_array.*))); KEEP(*(.init_array*)); PROVIDE_HIDDEN(__init_array_end = .); } > FLASH
  .fini_array : { PROVIDE_HIDDEN(__fini_array_start = .); KEEP(*(SORT(.fini_array.*))); KEEP(*(.fini_array*)); PROVIDE_HIDDEN(__fini_array_end = .); } > FLASH

  . = ALIGN(4);
  __data_load__ = .;

  .data : AT(__data_load__)
  {
    __data_start__ = .;
    *(.data*)
    . = ALIGN(4);
    __data_end__ = .;
  } > RAM

  .bss (NOLOAD) :
  {
    __bss_start__ = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end__ = .;
  } > RAM

  /* newlib's sbrk starts the heap at `end` (printf's buffers use it). */
  . = ALIGN(8);
  end = .;
  __end__ = .;

  __stack_top__ = ORIGIN(RAM) + LENGTH(RAM);
  __stack_limit__ = __stack_top__ - STACK_BYTES;
  ASSERT(end <= __stack_limit__, "data, bss and heap overlap the stack")
}
