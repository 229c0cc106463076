/*
 * mps2.ld — memory map of the Arm MPS2 boards QEMU emulates (AN385: Cortex-M3, AN386: Cortex-M4).
 * Code in the first SSRAM at 0x00000000, data in the SSRAM at 0x20000000. The RAM length is
 * set to what a Labmate-class controller would give the explorer (256 KiB: 128 KiB for the
 * core's state, the rest for stack, frame buffers and the platform), so a core that outgrows
 * it fails to link instead of silently working on the emulator's larger RAM.
 */
ENTRY(Reset_Handler)

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 1024K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 256K
}

_stack_size = 16K;

SECTIONS
{
    .text : {
        KEEP(*(.vectors))
        *(.text*)
        *(.rodata*)
        . = ALIGN(4);
    } > FLASH

    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

    _data_load = LOADADDR(.data);
    .data : {
        _data_start = .;
        *(.data*)
        . = ALIGN(4);
        _data_end = .;
    } > RAM AT > FLASH

    .bss (NOLOAD) : {
        _bss_start = .;
        *(.bss*)
        *(COMMON)
        . = ALIGN(4);
        _bss_end = .;
    } > RAM

    .stack (NOLOAD) : {
        . = ALIGN(8);
        . = . + _stack_size;
        _stack_top = .;
    } > RAM

    /* newlib's sbrk is never linked: no heap on the target. */
}
