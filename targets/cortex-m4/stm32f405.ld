/* STM32F405/407 class, 168 MHz Cortex-M4F: 1 MiB flash at 0x08000000, 128 KiB SRAM at
   0x20000000 (the 64 KiB CCM is left unused). Also the memory map of qemu's
   netduinoplus2 machine (an STM32F405), on which the image runs in the tests. */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}

_estack = ORIGIN(RAM) + LENGTH(RAM);
_min_stack_size = 24K;  /* the unit image peaked at 15236 bytes (holding-100 load: a parameter blob on the stack) */

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH

  .text :
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH

  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  .init_array :
  {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  /* Neither copied nor zeroed by the startup: the parameter store's RAM record survives a
     reset (ram_parameter_store.hpp). First in RAM, below the painted stack. */
  .noinit (NOLOAD) :
  {
    . = ALIGN(4);
    *(.noinit .noinit.*)
    . = ALIGN(4);
  } > RAM

  _sidata = LOADADDR(.data);
  .data :
  {
    . = ALIGN(4);
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > FLASH

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    _sbss = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > RAM

  /* Fails the link if static data leaves less than the minimum stack. */
  .stack_check (NOLOAD) :
  {
    . = ALIGN(8);
    . = . + _min_stack_size;
  } > RAM

  /DISCARD/ : { *(.ARM.attributes) *(.comment) }
}
