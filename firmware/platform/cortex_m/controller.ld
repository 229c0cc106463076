/*
 * controller.ld — memory map of the reference controller (STM32F405 class: 1 MiB flash, 192 KiB
 * RAM), laid on QEMU's MPS2 boards (AN385: Cortex-M3, AN386: Cortex-M4), which load code at
 * 0x00000000 and have RAM at 0x20000000. The lengths are the part's, not the emulator's (4 MiB
 * each), so a firmware that outgrows the part fails to link instead of running on QEMU only.
 *
 * RAM, from its start:
 *   .stack  4 KiB, _stack_bottom .. _stack_top; the stack grows down towards the start of RAM,
 *           so an overflow leaves RAM, into the MPU's no-access band below it, instead of
 *           overwriting data (cortex_m.h)
 *   .data   initialised data, loaded from flash by the reset handler
 *   .bss    zeroed data: the explorer's 128 KiB state, the application's buffers
 * and no heap: nothing may be allocated on the controller.
 *
 * FLASH's last 256 KiB (sectors 10 and 11 of the part, 128 KiB each) are SNAPSHOT: no code or data
 * goes there; it keeps the explorer's snapshot across a reset (port_snapshot_area, port.h). Under
 * QEMU it is plain memory that a system reset leaves as it was, as flash would. The assertions below stop the link
 * when a heap section appears or the C library's allocator (malloc, _sbrk) is pulled in; `end`
 * and `_end`, which newlib's _sbrk takes as the heap's start, are deliberately not defined.
 */
ENTRY(Reset_Handler)

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 768K
    SNAPSHOT (r): ORIGIN = 0x000C0000, LENGTH = 256K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 192K
}

_stack_size = 4K;

SECTIONS
{
    .stack (NOLOAD) : {
        . = ALIGN(8);
        _stack_bottom = .;
        . = . + _stack_size;
        . = ALIGN(8);
        _stack_top = .;
    } > RAM

    .text : {
        KEEP(*(.vectors))
        *(.text*)
        *(.rodata*)
        . = ALIGN(4);
    } > FLASH

    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

    _data_load = LOADADDR(.data);
    .data : {
        . = ALIGN(4);
        _data_start = .;
        *(.data*)
        . = ALIGN(4);
        _data_end = .;
    } > RAM AT > FLASH

    .bss (NOLOAD) : {
        . = ALIGN(4);
        _bss_start = .;
        *(.bss*)
        *(COMMON)
        . = ALIGN(4);
        _bss_end = .;
    } > RAM

    .heap (NOLOAD) : { *(.heap*) } > RAM

    .snapshot (NOLOAD) : {
        _snapshot_start = .;
        . = . + LENGTH(SNAPSHOT);
        _snapshot_end = .;
    } > SNAPSHOT
}

ASSERT(SIZEOF(.heap) == 0, "controller.ld: a .heap section: the controller has no heap")
ASSERT(!DEFINED(malloc) && !DEFINED(_malloc_r), "controller.ld: malloc is linked: the controller has no heap")
ASSERT(!DEFINED(_sbrk) && !DEFINED(_sbrk_r), "controller.ld: _sbrk is linked: the controller has no heap")
ASSERT(_stack_bottom == ORIGIN(RAM), "controller.ld: the stack must sit at the start of RAM")
