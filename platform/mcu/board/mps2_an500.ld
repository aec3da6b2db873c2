/* QEMU's mps2-an500 (Cortex-M7, ARM AN500 FPGA image), as `info mtree` of qemu-system-arm 7.2
 * shows it:
 *   0x00000000-0x003fffff  ZBT SSRAM1 (4 MB; mirrored at 0x00400000): code, read-only data and
 *                          the vector table (VTOR resets to 0), loaded by -kernel; "flash"
 *   0x20000000-0x203fffff  ZBT SSRAM2/3 (4 MB; mirrored at 0x20400000): data, bss, heap, stack
 *   0x60000000-0x60ffffff  PSRAM (16 MB): unused
 * On the board the first region is flash and .data is copied from it at reset; the image does
 * the same here, so the sizes arm-none-eabi-size reports (text + data in flash, data + bss +
 * heap + stack in RAM) are what a real part needs. */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* The main (and only) stack; painted at reset for the high-water mark (docs/mcu.md). */
__stack_size__ = 32K;
/* Start-up heap for the self-test harness only (the scenario's motion tables); _sbrk refuses
 * every request once the image calls mcu::lock_heap() (platform/mcu/board/src/syscalls.cpp). */
__heap_size__ = 16K;

SECTIONS
{
  .isr_vector ORIGIN(FLASH) :
  {
    LONG(__stack_top__)          /* initial MSP */
    KEEP(*(.isr_vector))         /* Reset_Handler, the exceptions */
  } > FLASH

  .text :
  {
    *(.text .text.*)
    *(.glue_7 .glue_7t .vfp11_veneer .v4_bx)
    . = ALIGN(4);
  } > FLASH

  .rodata :
  {
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  .init_array :
  {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  .data :
  {
    . = ALIGN(8);
    __data_start__ = .;
    *(.data .data.*)
    . = ALIGN(8);
    __data_end__ = .;
  } > RAM AT > FLASH
  __data_load__ = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    . = ALIGN(8);
    __bss_start__ = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(8);
    __bss_end__ = .;
  } > RAM

  .heap (NOLOAD) :
  {
    . = ALIGN(8);
    __heap_start__ = .;
    . = . + __heap_size__;
    __heap_end__ = .;
  } > RAM

  .stack (NOLOAD) :
  {
    . = ALIGN(8);
    __stack_limit__ = .;
    . = . + __stack_size__;
    . = ALIGN(8);
    __stack_top__ = .;
  } > RAM

  /DISCARD/ : { *(.ARM.attributes.discard) }
}
